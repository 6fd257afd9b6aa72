// Pinhole + OpenCV-distortion projection of right-camera-frame points into either camera of
// the converged rig (eq. 4.1, 4.10), and the inverse: pixels to normalized image coordinates.
#pragma once
#include <opencv2/core.hpp>
#include <span>
#include <vector>

#include "engine/geometry/stereo_rig.h"

namespace gazeflow {

enum class Camera { kRight = 0, kLeft = 1 };

const CameraIntrinsics& intrinsics(const StereoRig& rig, Camera camera);

// A point of the right-camera frame expressed in `camera`'s own frame
// (identity for kRight, R * X + T for kLeft).
cv::Vec3d to_camera_frame(const StereoRig& rig, Camera camera, const cv::Vec3d& X_right);

// Centre of `camera` in the right-camera frame (origin for kRight, -R^T T for kLeft).
cv::Vec3d camera_centre(const StereoRig& rig, Camera camera);

// Normalized (x/z, y/z) coordinates -> distorted pixel, OpenCV k1 k2 p1 p2 k3 model
// (the same mapping as cv::projectPoints).
cv::Point2d distort_normalized(const CameraIntrinsics& cam, const cv::Point2d& normalized);

// Pixel -> undistorted normalized coordinates: inverse of distort_normalized, solved by
// Newton iterations to ~1e-12 (cv::undistortPoints' 5 fixed-point steps are not enough
// for sub-0.01 mm triangulation).
cv::Point2d undistort_to_normalized(const CameraIntrinsics& cam, const cv::Point2d& pixel);

// Pixel -> undistorted pixel K * normalized (the coordinates the fundamental matrix uses).
cv::Point2d undistort_pixel(const CameraIntrinsics& cam, const cv::Point2d& pixel);

// Projects a right-camera-frame point into `camera`'s image with distortion. Points at or
// behind the camera plane (z <= 0 in that camera) return false and leave *pixel untouched.
bool project(const StereoRig& rig, Camera camera, const cv::Vec3d& X_right, cv::Point2d* pixel);

// Batch form; a point behind the camera projects to (NaN, NaN).
std::vector<cv::Point2d> project(const StereoRig& rig, Camera camera,
                                 std::span<const cv::Vec3d> X_right);

// The ray of a pixel: the right-camera-frame point of `camera`'s pixel at depth `depth_mm`
// (z in that camera's frame).
cv::Vec3d backproject(const StereoRig& rig, Camera camera, const cv::Point2d& pixel,
                      double depth_mm);

}  // namespace gazeflow
