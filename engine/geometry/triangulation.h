// Stereo reconstruction of right/left pixel correspondences of the converged (not
// rectified) rig into the right-camera frame (thesis §4.2, eq. 4.10-4.12).
#pragma once
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "engine/geometry/stereo_rig.h"

namespace gazeflow {

struct TriangulationOptions {
  // Gauss-Newton refinement of the linear solution on the pixel reprojection error of both
  // images (with distortion); off = the linear (DLT) point on normalized coordinates.
  bool refine = true;
  // Refinement iterations at most (it stops earlier once a step is below 1e-9 mm).
  int max_iterations = 10;
};

struct TriangulatedPoint {
  cv::Vec3d X{0, 0, 0};  // right-camera frame, mm
  // Distance between the measured pixel and the reprojection of X, each image, px.
  double error_right_px = 0;
  double error_left_px = 0;
  // False when X is not in front of both cameras (or the rays are parallel); errors are
  // then +inf so a threshold rejects the match.
  bool valid = false;

  double max_error_px() const {
    return error_right_px > error_left_px ? error_right_px : error_left_px;
  }
};

// One correspondence: pixel x_r in the right image, x_l in the left image (eq. 4.11).
TriangulatedPoint triangulate(const StereoRig& rig, const cv::Point2d& right_px,
                              const cv::Point2d& left_px, const TriangulationOptions& options = {});

// Batch form: result[i] answers pair i. Spans of different lengths are a caller bug and
// give an empty result.
std::vector<TriangulatedPoint> triangulate(const StereoRig& rig,
                                           std::span<const cv::Point2d> right_px,
                                           std::span<const cv::Point2d> left_px,
                                           const TriangulationOptions& options = {});

}  // namespace gazeflow
