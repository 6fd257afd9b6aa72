// The reprojection residual of eq. 5.21 as a Ceres AutoDiff functor: one observation of model
// point X in one camera of keyframe k, parameterised by (angle-axis, t) of right_from_model.
//
// The observed pixel is undistorted once, outside the solver, to normalized coordinates; the
// residual is K's upper 2x2 times (predicted - observed) normalized coordinates. For the pinhole
// part that is exactly the pixel difference (u = fx x + s y + cx is affine in x, y), so the
// distortion model need not be templated; with lens distortion the residual is measured in
// undistorted pixels, which differ from distorted ones by the distortion's local scale (within a
// few % over the test rig's image) and are the units the pose stage uses too (docs/pose.md).
#pragma once
#include <ceres/autodiff_cost_function.h>
#include <ceres/rotation.h>

#include <opencv2/core.hpp>

namespace gazeflow {

class BaReprojectionError {
 public:
  // observed: undistorted normalized coordinates of the measured pixel; K: that camera's
  // intrinsics; cam_R, cam_t: that camera from the right camera (identity for the right camera,
  // the rig's R, T for the left one: X_left = R X_right + T).
  BaReprojectionError(const cv::Point2d& observed, const cv::Matx33d& K, const cv::Matx33d& cam_R,
                      const cv::Vec3d& cam_t)
      : observed_(observed), K_(K), cam_R_(cam_R), cam_t_(cam_t) {}

  // pose[0..2]: angle-axis of right_from_model's R, pose[3..5]: its t (mm); point: X_model (mm).
  template <typename T>
  bool operator()(const T* pose, const T* point, T* residual) const {
    T X_right[3];
    ceres::AngleAxisRotatePoint(pose, point, X_right);
    for (int i = 0; i < 3; ++i) X_right[i] += pose[3 + i];
    T X_cam[3];
    for (int r = 0; r < 3; ++r)
      X_cam[r] = cam_R_(r, 0) * X_right[0] + cam_R_(r, 1) * X_right[1] + cam_R_(r, 2) * X_right[2] +
                 cam_t_[r];
    // Behind the camera the projection is meaningless: Ceres rejects the step.
    if (!(X_cam[2] > T(0))) return false;
    const T dx = X_cam[0] / X_cam[2] - observed_.x;
    const T dy = X_cam[1] / X_cam[2] - observed_.y;
    residual[0] = K_(0, 0) * dx + K_(0, 1) * dy;
    residual[1] = K_(1, 1) * dy;
    return true;
  }

  static ceres::CostFunction* Create(const cv::Point2d& observed, const cv::Matx33d& K,
                                     const cv::Matx33d& cam_R, const cv::Vec3d& cam_t) {
    return new ceres::AutoDiffCostFunction<BaReprojectionError, 2, 6, 3>(
        new BaReprojectionError(observed, K, cam_R, cam_t));
  }

 private:
  cv::Point2d observed_;
  cv::Matx33d K_;
  cv::Matx33d cam_R_;
  cv::Vec3d cam_t_;
};

}  // namespace gazeflow
