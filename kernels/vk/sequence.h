// One reusable command buffer with its pool and fence: record, submit, wait (a small
// counterpart of Kompute's Sequence). Submitting and waiting may happen on different
// threads, one call at a time.
#pragma once
#include <memory>

#include <vulkan/vulkan.h>

#include "base/status.h"
#include "kernels/vk/device.h"

namespace gazeflow::vk {

class Sequence {
 public:
  ~Sequence();
  Sequence(const Sequence&) = delete;
  Sequence& operator=(const Sequence&) = delete;
  static Status create(std::shared_ptr<Device> device, std::unique_ptr<Sequence>* out);
  // Resets and begins the command buffer (one-time submit).
  Status begin();
  // Ends and submits; pending() until wait() returns.
  Status submit();
  // Blocks until the submitted commands have run (Ok at once when nothing is pending).
  Status wait();
  bool pending() const { return pending_; }
  // Ends, submits and waits for completion.
  Status submit_and_wait();
  VkCommandBuffer cmd() const { return cmd_; }
  // A global memory dependency between two pipeline stages.
  void barrier(VkPipelineStageFlags src_stage, VkAccessFlags src_access,
               VkPipelineStageFlags dst_stage, VkAccessFlags dst_access) const;

 private:
  Sequence() = default;
  std::shared_ptr<Device> device_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  bool pending_ = false;
};

}  // namespace gazeflow::vk
