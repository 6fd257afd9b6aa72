// Pixel <-> normalized image coordinates for the pose solvers: POSIT, LM and RANSAC all work on
// undistorted normalized points (x/z, y/z) and convert residuals to pixels with one focal length.
#pragma once
#include <vector>

#include <opencv2/core.hpp>

#include "engine/geometry/stereo_rig.h"

namespace gazeflow {

// Undistorts pixel points with K and D (cv::undistortPoints) into normalized coordinates.
std::vector<cv::Point2d> normalize_points(const std::vector<cv::Point2d>& pixels,
                                          const CameraIntrinsics& intrinsics);

// The focal length used to express normalized residuals in pixels: (fx + fy) / 2.
double focal_px(const CameraIntrinsics& intrinsics);

}  // namespace gazeflow
