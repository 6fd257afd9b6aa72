// CPU backend of the integral projections (eq. 6.1-6.2): row and column means per rect.
#include <string>

#include <tbb/parallel_for.h>

#include "kernels/projections.h"

namespace gazeflow {
namespace {

class ProjectionKernelCpu final : public ProjectionKernel {
 public:
  const char* name() const override { return "cpu"; }

  Status run(std::span<const cv::Mat> images, std::span<const ProjectionJob> jobs,
             std::span<ProjectionResult> results) override {
    if (results.size() < jobs.size()) return Status::Error("projections: too few results");
    for (size_t i = 0; i < jobs.size(); ++i) {
      const int im = jobs[i].image;
      if (im < 0 || im >= static_cast<int>(images.size()))
        return Status::Error("projection job " + std::to_string(i) + ": no image " + std::to_string(im));
      if (images[im].type() != CV_8UC1)
        return Status::Error("projection job " + std::to_string(i) + ": image is not 8-bit grey");
    }
    tbb::parallel_for(size_t(0), jobs.size(), [&](size_t i) {
      const cv::Mat& img = images[jobs[i].image];
      ProjectionResult& r = results[i];
      r.rect = jobs[i].rect & cv::Rect(0, 0, img.cols, img.rows);
      r.row_means.assign(r.rect.height, 0.f);
      r.col_means.assign(r.rect.width, 0.f);
      if (r.rect.area() <= 0) return;
      std::vector<uint32_t> cols(r.rect.width, 0);
      for (int y = 0; y < r.rect.height; ++y) {
        const uint8_t* p = img.ptr<uint8_t>(r.rect.y + y) + r.rect.x;
        uint32_t s = 0;
        for (int x = 0; x < r.rect.width; ++x) {
          s += p[x];
          cols[x] += p[x];
        }
        r.row_means[y] = static_cast<float>(double(s) / r.rect.width);
      }
      for (int x = 0; x < r.rect.width; ++x)
        r.col_means[x] = static_cast<float>(double(cols[x]) / r.rect.height);
    });
    return Status::Ok();
  }
};

}  // namespace

std::unique_ptr<ProjectionKernel> make_projection_kernel_cpu() {
  return std::make_unique<ProjectionKernelCpu>();
}

}  // namespace gazeflow
