// A compute pipeline built from embedded SPIR-V (shaders::spirv), with descriptor sets of
// storage buffers (one per batch that may be in flight), a push-constant block and
// specialization constants.
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "base/status.h"
#include "kernels/vk/device.h"

namespace gazeflow::vk {

// A buffer and how many bytes of it a binding exposes.
struct BufferRange {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize bytes = 0;
};

class ComputePipeline {
 public:
  ~ComputePipeline();
  ComputePipeline(const ComputePipeline&) = delete;
  ComputePipeline& operator=(const ComputePipeline&) = delete;
  // `specialization[i]` is the uint value of constant_id i. Bindings 0..n_buffers-1 are
  // storage buffers. `n_sets` descriptor sets, so that each batch in flight has its own.
  static Status create(std::shared_ptr<Device> device, const std::string& shader,
                       uint32_t n_buffers, uint32_t push_bytes,
                       std::span<const uint32_t> specialization,
                       std::unique_ptr<ComputePipeline>* out, uint32_t n_sets = 1);
  // Points binding i of descriptor set `set` at buffers[i] (capped at
  // maxStorageBufferRange). Only while no submitted command buffer uses that set.
  void bind(std::span<const BufferRange> buffers, uint32_t set = 0);
  // Records bind + push + dispatch of `groups` workgroups, folded into a 2D grid when
  // they exceed the x limit; shaders flatten gl_WorkGroupID and skip the overhang.
  void record(VkCommandBuffer cmd, const void* push, uint32_t groups, uint32_t set = 0) const;

 private:
  ComputePipeline() = default;
  std::shared_ptr<Device> device_;
  uint32_t n_buffers_ = 0;
  uint32_t push_bytes_ = 0;
  VkShaderModule module_ = VK_NULL_HANDLE;
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout layout_ = VK_NULL_HANDLE;
  VkPipeline pipeline_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_ = VK_NULL_HANDLE;
  std::vector<VkDescriptorSet> sets_;
};

}  // namespace gazeflow::vk
