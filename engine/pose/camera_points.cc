// Undistortion to normalized coordinates and the pixel scale of residuals.
#include "engine/pose/camera_points.h"

#include <opencv2/calib3d.hpp>

namespace gazeflow {

std::vector<cv::Point2d> normalize_points(const std::vector<cv::Point2d>& pixels,
                                          const CameraIntrinsics& intrinsics) {
  std::vector<cv::Point2d> normalized;
  if (pixels.empty()) return normalized;
  cv::undistortPoints(pixels, normalized, cv::Mat(intrinsics.K), cv::Mat(intrinsics.D));
  return normalized;
}

double focal_px(const CameraIntrinsics& intrinsics) {
  return 0.5 * (intrinsics.K(0, 0) + intrinsics.K(1, 1));
}

}  // namespace gazeflow
