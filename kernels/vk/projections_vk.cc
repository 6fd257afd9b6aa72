// Vulkan integral projections (thesis §6.1.3, eq. 6.1-6.2): rectangles are clipped on the
// host, summed on the device in exact integers, one workgroup per rectangle.
#include "kernels/vk/projections_vk.h"

#include <cstring>
#include <vector>

#include "kernels/vk/image_pack.h"

namespace gazeflow::vk {
namespace {

constexpr uint32_t kGroup = 64;

// Mirrors `struct Job` of integral_projections.comp.
struct GpuJob {
  int32_t rect[4];   // x, y, w, h (clipped, non-empty)
  uint32_t info[4];  // first image byte, image width, first output float, unused
};

}  // namespace

ProjectionKernelVk::ProjectionKernelVk(std::shared_ptr<Device> device)
    : device_(device),
      images_(device, StagedBuffer::Direction::kUpload),
      jobs_(device, StagedBuffer::Direction::kUpload),
      out_(device, StagedBuffer::Direction::kDownload) {}

Status ProjectionKernelVk::create(std::shared_ptr<Device> device,
                                  std::unique_ptr<ProjectionKernelVk>* out) {
  auto k = std::unique_ptr<ProjectionKernelVk>(new ProjectionKernelVk(device));
  const uint32_t spec[] = {kGroup};
  Status s = ComputePipeline::create(device, "integral_projections", 3, sizeof(uint32_t), spec,
                                     &k->pipeline_);
  if (!s.ok()) return s;
  s = Sequence::create(device, &k->sequence_);
  if (!s.ok()) return s;
  *out = std::move(k);
  return Status::Ok();
}

Status ProjectionKernelVk::run(std::span<const cv::Mat> images,
                               std::span<const ProjectionJob> jobs,
                               std::span<ProjectionResult> results) {
  if (results.size() < jobs.size())
    return Status::Error("projections run: " + std::to_string(results.size()) +
                         " results for " + std::to_string(jobs.size()) + " jobs");
  Status s = check_gray8(images);
  if (!s.ok()) return s;
  std::vector<GpuJob> gpu;
  std::vector<int> gpu_of(jobs.size(), -1);
  std::vector<bool> used(images.size(), false);
  uint64_t out_floats = 0;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const ProjectionJob& job = jobs[i];
    if (job.image < 0 || job.image >= static_cast<int>(images.size()))
      return Status::Error("projection job " + std::to_string(i) + ": no image " +
                           std::to_string(job.image));
    const cv::Mat& img = images[job.image];
    ProjectionResult& r = results[i];
    r.rect = job.rect & cv::Rect(0, 0, img.cols, img.rows);
    r.row_means.clear();
    r.col_means.clear();
    if (r.rect.empty()) {
      r.rect = cv::Rect();
      continue;
    }
    GpuJob g{{r.rect.x, r.rect.y, r.rect.width, r.rect.height},
             {0, packed_pitch(img.cols), static_cast<uint32_t>(out_floats), 0}};
    out_floats += uint64_t(r.rect.width) + r.rect.height;
    used[job.image] = true;
    gpu_of[i] = static_cast<int>(gpu.size());
    gpu.push_back(g);
  }
  if (gpu.empty()) return Status::Ok();

  std::vector<uint32_t> offsets;
  uint64_t image_bytes = 0;
  s = pack_images(images, used, &images_, &offsets, &image_bytes);
  if (!s.ok()) return s;
  const uint64_t max_range = device_->limits().maxStorageBufferRange;
  if (image_bytes > max_range || out_floats * 4 > max_range)
    return Status::Error("projections run: data exceed the device's storage buffer range");
  for (size_t i = 0; i < jobs.size(); ++i)
    if (gpu_of[i] >= 0) gpu[gpu_of[i]].info[0] = offsets[jobs[i].image];
  const uint64_t job_bytes = gpu.size() * sizeof(GpuJob);
  s = jobs_.reserve(job_bytes);
  if (s.ok()) s = out_.reserve(out_floats * 4);
  if (!s.ok()) return s;
  std::memcpy(jobs_.host(), gpu.data(), job_bytes);
  const BufferRange ranges[] = {{images_.device_buffer(), images_.capacity()},
                                {jobs_.device_buffer(), jobs_.capacity()},
                                {out_.device_buffer(), out_.capacity()}};
  pipeline_->bind(ranges);

  s = sequence_->begin();
  if (!s.ok()) return s;
  VkCommandBuffer cmd = sequence_->cmd();
  images_.record_upload(cmd, 0, image_bytes);
  jobs_.record_upload(cmd, 0, job_bytes);
  if (!images_.unified())
    sequence_->barrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  const uint32_t n_jobs = static_cast<uint32_t>(gpu.size());
  pipeline_->record(cmd, &n_jobs, n_jobs);
  if (!out_.unified()) {
    sequence_->barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    out_.record_download(cmd, out_floats * 4);
    sequence_->barrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  } else {
    sequence_->barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  }
  s = sequence_->submit_and_wait();
  if (!s.ok()) return s;

  const float* out = static_cast<const float*>(out_.host());
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (gpu_of[i] < 0) continue;
    const GpuJob& g = gpu[gpu_of[i]];
    ProjectionResult& r = results[i];
    const float* rows = out + g.info[2];
    r.row_means.assign(rows, rows + r.rect.height);
    r.col_means.assign(rows + r.rect.height, rows + r.rect.height + r.rect.width);
  }
  return Status::Ok();
}

}  // namespace gazeflow::vk
