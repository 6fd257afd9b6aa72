// The calibrated stereo rig (docs/formats.md rig.yml): the right camera is the reference frame,
// X_left = R * X_right + T (mm).
#pragma once
#include <opencv2/core.hpp>

namespace gazeflow {

struct CameraIntrinsics {
  cv::Matx33d K = cv::Matx33d::eye();
  cv::Matx<double, 1, 5> D = cv::Matx<double, 1, 5>::zeros();  // OpenCV k1 k2 p1 p2 k3
};

struct StereoRig {
  int image_width = 0;
  int image_height = 0;
  double fps = 30.0;
  CameraIntrinsics right;
  CameraIntrinsics left;
  cv::Matx33d R = cv::Matx33d::eye();  // cam_left_from_cam_right rotation
  cv::Vec3d T{0, 0, 0};                // cam_left_from_cam_right translation, mm

  // 3x4 projection matrices K [R|t] of each camera for points in the right-camera frame.
  cv::Matx34d projection_right() const;
  cv::Matx34d projection_left() const;
};

}  // namespace gazeflow
