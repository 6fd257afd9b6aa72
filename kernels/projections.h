// Integral projections (thesis §6.1.3, eq. 6.1-6.2): for each rectangle of an image,
// the mean of every row and of every column.
#pragma once
#include <memory>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"

namespace gazeflow {

struct ProjectionJob {
  int image = 0;
  cv::Rect rect;  // clipped to the image
};

struct ProjectionResult {
  cv::Rect rect;                  // clipped rectangle; empty -> no data
  std::vector<float> row_means;   // rect.height values, eq. 6.1 (horizontal projection)
  std::vector<float> col_means;   // rect.width values, eq. 6.2 (vertical projection)
};

class ProjectionKernel {
 public:
  virtual ~ProjectionKernel() = default;
  virtual const char* name() const = 0;
  virtual Status run(std::span<const cv::Mat> images, std::span<const ProjectionJob> jobs,
                     std::span<ProjectionResult> results) = 0;
};

std::unique_ptr<ProjectionKernel> make_projection_kernel_cpu();

}  // namespace gazeflow
