// The Vulkan ProjectionKernel (shaders/integral_projections.comp): every rectangle of a
// batch in one dispatch.
#pragma once
#include <memory>

#include "kernels/projections.h"
#include "kernels/vk/buffer.h"
#include "kernels/vk/device.h"
#include "kernels/vk/pipeline.h"
#include "kernels/vk/sequence.h"

namespace gazeflow::vk {

class ProjectionKernelVk final : public ProjectionKernel {
 public:
  static Status create(std::shared_ptr<Device> device, std::unique_ptr<ProjectionKernelVk>* out);
  const char* name() const override { return "projections_vulkan"; }
  Status run(std::span<const cv::Mat> images, std::span<const ProjectionJob> jobs,
             std::span<ProjectionResult> results) override;

 private:
  explicit ProjectionKernelVk(std::shared_ptr<Device> device);
  std::shared_ptr<Device> device_;
  std::unique_ptr<ComputePipeline> pipeline_;
  std::unique_ptr<Sequence> sequence_;
  StagedBuffer images_, jobs_, out_;
};

}  // namespace gazeflow::vk
