// Rigid head pose (cam_from_model) and its frame algebra: compose, inverse, projection and the
// right <-> left camera conversion of eq. 5.14 through the calibrated StereoRig.
#pragma once
#include <opencv2/core.hpp>

#include "engine/geometry/stereo_rig.h"

namespace gazeflow {

// X_cam = R * X_model + t (mm). Named by use: right_from_model, left_from_model, ...
struct Pose {
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t{0, 0, 0};

  cv::Vec3d apply(const cv::Vec3d& X) const { return R * X + t; }
  cv::Point3d apply(const cv::Point3d& X) const {
    const cv::Vec3d y = apply(cv::Vec3d(X.x, X.y, X.z));
    return {y[0], y[1], y[2]};
  }
};

// a_from_c = a_from_b * b_from_c.
Pose compose(const Pose& a_from_b, const Pose& b_from_c);
// b_from_a from a_from_b.
Pose inverse(const Pose& a_from_b);

// The rig extrinsics as a pose: X_left = rig.R * X_right + rig.T.
Pose left_from_right(const StereoRig& rig);
// eq. 5.14: a pose estimated in one camera expressed in the other one.
Pose to_left_camera(const Pose& right_from_model, const StereoRig& rig);
Pose to_right_camera(const Pose& left_from_model, const StereoRig& rig);

// Pinhole projection to normalized image coordinates (x/z, y/z). Returns false when the point
// is not strictly in front of the camera.
bool project_normalized(const Pose& cam_from_model, const cv::Point3d& X, cv::Point2d* x);

// Nearest rotation matrix in the Frobenius sense (SVD, det = +1).
cv::Matx33d nearest_rotation(const cv::Matx33d& M);

}  // namespace gazeflow
