// Buffer allocation (one allocation per buffer: the kernels own a handful of large,
// long-lived buffers that grow geometrically) and the staging copies.
#include "kernels/vk/buffer.h"

#include <algorithm>
#include <cstring>

namespace gazeflow::vk {

Buffer::~Buffer() {
  if (!device_) return;
  VkDevice d = device_->handle();
  if (mapped_) vkUnmapMemory(d, memory_);
  if (buffer_ != VK_NULL_HANDLE) vkDestroyBuffer(d, buffer_, nullptr);
  if (memory_ != VK_NULL_HANDLE) vkFreeMemory(d, memory_, nullptr);
}

Status Buffer::create(std::shared_ptr<Device> device, VkDeviceSize bytes,
                      VkBufferUsageFlags usage, Kind kind, std::unique_ptr<Buffer>* out) {
  if (bytes == 0) return Status::Error("a Vulkan buffer cannot be empty");
  auto b = std::unique_ptr<Buffer>(new Buffer());
  b->device_ = device;
  b->size_ = bytes;
  VkDevice d = device->handle();
  auto info = vk_struct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.size = bytes;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkResult r = vkCreateBuffer(d, &info, nullptr, &b->buffer_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkCreateBuffer", r));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(d, b->buffer_, &req);

  constexpr VkMemoryPropertyFlags kHost =
      VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  int type = -1;
  switch (kind) {
    case Kind::kDevice:
      type = device->memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
      break;
    case Kind::kUpload:
      type = device->memory_type(req.memoryTypeBits, kHost);
      break;
    case Kind::kReadback:
      type = device->memory_type(req.memoryTypeBits, kHost, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
      break;
    case Kind::kShared:
      type = device->memory_type(req.memoryTypeBits, kHost | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                 VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
      if (type < 0) type = device->memory_type(req.memoryTypeBits, kHost);
      break;
  }
  if (type < 0) return Status::Error("no suitable Vulkan memory type for a buffer");
  auto alloc = vk_struct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = static_cast<uint32_t>(type);
  r = vkAllocateMemory(d, &alloc, nullptr, &b->memory_);
  if (r != VK_SUCCESS) {
    b->memory_ = VK_NULL_HANDLE;
    return Status::Error(vk_error("vkAllocateMemory", r) + " (" + std::to_string(bytes) + " bytes)");
  }
  r = vkBindBufferMemory(d, b->buffer_, b->memory_, 0);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkBindBufferMemory", r));
  if (kind != Kind::kDevice) {
    r = vkMapMemory(d, b->memory_, 0, VK_WHOLE_SIZE, 0, &b->mapped_);
    if (r != VK_SUCCESS) {
      b->mapped_ = nullptr;
      return Status::Error(vk_error("vkMapMemory", r));
    }
  }
  *out = std::move(b);
  return Status::Ok();
}

Status StagedBuffer::reserve(VkDeviceSize bytes, bool* reallocated) {
  if (reallocated) *reallocated = false;
  if (host_ && host_->size() >= bytes) return Status::Ok();
  // Geometric growth so that a slowly growing workload reallocates O(log n) times.
  const VkDeviceSize size = std::max<VkDeviceSize>({bytes, 2 * capacity(), 4096});
  const bool unified = device_->unified_memory();
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  std::unique_ptr<Buffer> host, dev;
  Status s;
  if (unified) {
    s = Buffer::create(device_, size, storage, Buffer::Kind::kShared, &host);
  } else if (direction_ == Direction::kUpload) {
    s = Buffer::create(device_, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, Buffer::Kind::kUpload, &host);
    if (s.ok())
      s = Buffer::create(device_, size, storage | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         Buffer::Kind::kDevice, &dev);
  } else {
    s = Buffer::create(device_, size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, Buffer::Kind::kReadback, &host);
    if (s.ok())
      s = Buffer::create(device_, size, storage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                         Buffer::Kind::kDevice, &dev);
  }
  if (!s.ok()) return s;
  if (host_) std::memcpy(host->mapped(), host_->mapped(), host_->size());
  host_ = std::move(host);
  device_buf_ = std::move(dev);
  if (reallocated) *reallocated = true;
  return Status::Ok();
}

void StagedBuffer::record_upload(VkCommandBuffer cmd, VkDeviceSize offset, VkDeviceSize bytes) const {
  if (unified() || bytes == 0) return;
  VkBufferCopy copy{offset, offset, bytes};
  vkCmdCopyBuffer(cmd, host_->handle(), device_buf_->handle(), 1, &copy);
}

void StagedBuffer::record_download(VkCommandBuffer cmd, VkDeviceSize bytes) const {
  if (unified() || bytes == 0) return;
  VkBufferCopy copy{0, 0, bytes};
  vkCmdCopyBuffer(cmd, device_buf_->handle(), host_->handle(), 1, &copy);
}

}  // namespace gazeflow::vk
