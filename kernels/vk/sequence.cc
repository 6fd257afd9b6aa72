// Command recording and synchronous submission. Each kernel owns its Sequence, so command
// pools are never shared between threads; only the queue is (Device locks it).
#include "kernels/vk/sequence.h"

namespace gazeflow::vk {

Sequence::~Sequence() {
  if (!device_) return;
  VkDevice d = device_->handle();
  // A pool must not be freed while the device may still execute its command buffer.
  if (pending_) vkWaitForFences(d, 1, &fence_, VK_TRUE, UINT64_MAX);
  if (fence_) vkDestroyFence(d, fence_, nullptr);
  if (pool_) vkDestroyCommandPool(d, pool_, nullptr);  // frees cmd_
}

Status Sequence::create(std::shared_ptr<Device> device, std::unique_ptr<Sequence>* out) {
  auto s = std::unique_ptr<Sequence>(new Sequence());
  s->device_ = device;
  VkDevice d = device->handle();
  auto pool = vk_struct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
  pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pool.queueFamilyIndex = device->queue_family();
  VkResult r = vkCreateCommandPool(d, &pool, nullptr, &s->pool_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkCreateCommandPool", r));
  auto alloc = vk_struct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
  alloc.commandPool = s->pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  r = vkAllocateCommandBuffers(d, &alloc, &s->cmd_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkAllocateCommandBuffers", r));
  auto fence = vk_struct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  r = vkCreateFence(d, &fence, nullptr, &s->fence_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkCreateFence", r));
  *out = std::move(s);
  return Status::Ok();
}

Status Sequence::begin() {
  VkResult r = vkResetCommandBuffer(cmd_, 0);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkResetCommandBuffer", r));
  auto info = vk_struct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  r = vkBeginCommandBuffer(cmd_, &info);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkBeginCommandBuffer", r));
  return Status::Ok();
}

Status Sequence::submit() {
  VkResult r = vkEndCommandBuffer(cmd_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkEndCommandBuffer", r));
  Status s = device_->submit(cmd_, fence_);
  if (s.ok()) pending_ = true;
  return s;
}

Status Sequence::wait() {
  if (!pending_) return Status::Ok();
  pending_ = false;
  return device_->wait(fence_);
}

Status Sequence::submit_and_wait() {
  Status s = submit();
  return s.ok() ? wait() : s;
}

void Sequence::barrier(VkPipelineStageFlags src_stage, VkAccessFlags src_access,
                       VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) const {
  auto b = vk_struct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  vkCmdPipelineBarrier(cmd_, src_stage, dst_stage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

}  // namespace gazeflow::vk
