// Compute pipeline creation and dispatch recording.
#include "kernels/vk/pipeline.h"

#include <algorithm>

#include "shaders/spirv.h"

namespace gazeflow::vk {

ComputePipeline::~ComputePipeline() {
  if (!device_) return;
  VkDevice d = device_->handle();
  if (pool_) vkDestroyDescriptorPool(d, pool_, nullptr);
  if (pipeline_) vkDestroyPipeline(d, pipeline_, nullptr);
  if (layout_) vkDestroyPipelineLayout(d, layout_, nullptr);
  if (set_layout_) vkDestroyDescriptorSetLayout(d, set_layout_, nullptr);
  if (module_) vkDestroyShaderModule(d, module_, nullptr);
}

Status ComputePipeline::create(std::shared_ptr<Device> device, const std::string& shader,
                               uint32_t n_buffers, uint32_t push_bytes,
                               std::span<const uint32_t> specialization,
                               std::unique_ptr<ComputePipeline>* out, uint32_t n_sets) {
  n_sets = std::max(1u, n_sets);
  auto p = std::unique_ptr<ComputePipeline>(new ComputePipeline());
  p->device_ = device;
  p->n_buffers_ = n_buffers;
  p->push_bytes_ = push_bytes;
  VkDevice d = device->handle();
  const std::span<const uint32_t> code = shaders::spirv(shader);
  if (code.empty()) return Status::Error("no embedded SPIR-V named " + shader);

  auto module = vk_struct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  module.codeSize = code.size() * sizeof(uint32_t);
  module.pCode = code.data();
  VkResult r = vkCreateShaderModule(d, &module, nullptr, &p->module_);
  if (r != VK_SUCCESS) return Status::Error(shader + ": " + vk_error("vkCreateShaderModule", r));

  std::vector<VkDescriptorSetLayoutBinding> bindings(n_buffers);
  for (uint32_t i = 0; i < n_buffers; ++i)
    bindings[i] = {i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  auto set_info = vk_struct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  set_info.bindingCount = n_buffers;
  set_info.pBindings = bindings.data();
  r = vkCreateDescriptorSetLayout(d, &set_info, nullptr, &p->set_layout_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkCreateDescriptorSetLayout", r));

  VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
  auto layout = vk_struct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  layout.setLayoutCount = 1;
  layout.pSetLayouts = &p->set_layout_;
  layout.pushConstantRangeCount = push_bytes ? 1 : 0;
  layout.pPushConstantRanges = &push;
  r = vkCreatePipelineLayout(d, &layout, nullptr, &p->layout_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkCreatePipelineLayout", r));

  std::vector<VkSpecializationMapEntry> entries(specialization.size());
  for (uint32_t i = 0; i < specialization.size(); ++i)
    entries[i] = {i, i * static_cast<uint32_t>(sizeof(uint32_t)), sizeof(uint32_t)};
  VkSpecializationInfo spec{};
  spec.mapEntryCount = static_cast<uint32_t>(entries.size());
  spec.pMapEntries = entries.data();
  spec.dataSize = specialization.size() * sizeof(uint32_t);
  spec.pData = specialization.data();

  auto info = vk_struct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  info.stage = vk_struct<VkPipelineShaderStageCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = p->module_;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = specialization.empty() ? nullptr : &spec;
  info.layout = p->layout_;
  r = vkCreateComputePipelines(d, VK_NULL_HANDLE, 1, &info, nullptr, &p->pipeline_);
  if (r != VK_SUCCESS) return Status::Error(shader + ": " + vk_error("vkCreateComputePipelines", r));

  VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, n_buffers * n_sets};
  auto pool = vk_struct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
  pool.maxSets = n_sets;
  pool.poolSizeCount = 1;
  pool.pPoolSizes = &size;
  r = vkCreateDescriptorPool(d, &pool, nullptr, &p->pool_);
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkCreateDescriptorPool", r));
  auto alloc = vk_struct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  alloc.descriptorPool = p->pool_;
  const std::vector<VkDescriptorSetLayout> layouts(n_sets, p->set_layout_);
  p->sets_.assign(n_sets, VK_NULL_HANDLE);
  alloc.descriptorSetCount = n_sets;
  alloc.pSetLayouts = layouts.data();
  r = vkAllocateDescriptorSets(d, &alloc, p->sets_.data());
  if (r != VK_SUCCESS) return Status::Error(vk_error("vkAllocateDescriptorSets", r));
  *out = std::move(p);
  return Status::Ok();
}

void ComputePipeline::bind(std::span<const BufferRange> buffers, uint32_t set) {
  std::vector<VkDescriptorBufferInfo> infos(n_buffers_);
  std::vector<VkWriteDescriptorSet> writes(n_buffers_);
  const VkDeviceSize range = device_->limits().maxStorageBufferRange;
  for (uint32_t i = 0; i < n_buffers_; ++i) {
    infos[i] = {buffers[i].buffer, 0, std::min(range, buffers[i].bytes)};
    writes[i] = vk_struct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    writes[i].dstSet = sets_.at(set);
    writes[i].dstBinding = i;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(device_->handle(), n_buffers_, writes.data(), 0, nullptr);
}

void ComputePipeline::record(VkCommandBuffer cmd, const void* push, uint32_t groups,
                             uint32_t set) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &sets_.at(set), 0,
                          nullptr);
  if (push_bytes_) vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes_, push);
  const uint32_t max_x = std::max(1u, device_->limits().maxComputeWorkGroupCount[0]);
  const uint32_t gx = std::min(groups, max_x);
  const uint32_t gy = (groups + gx - 1) / gx;
  vkCmdDispatch(cmd, gx, gy, 1);
}

}  // namespace gazeflow::vk
