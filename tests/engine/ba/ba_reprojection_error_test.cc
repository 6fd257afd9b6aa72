// The eq. 5.21 residual functor against the engine's projection: exact pixel differences without
// distortion (both cameras, with skew), zero at the truth with distortion, behind-camera rejection.
#include "engine/ba/ba_reprojection_error.h"

#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include <memory>

#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"
#include "engine/pose/pose.h"
#include "tests/engine/test_rig.h"

namespace gazeflow {
namespace {

struct OneObservation {
  StereoRig rig;
  double pose[6];
  double X[3] = {30, -20, -70};
  Pose right_from_model;
};

OneObservation make_observation(bool distortion) {
  OneObservation s;
  s.rig = testing::converged_test_rig(distortion);
  s.right_from_model = {rotation_from_ypr({25, -10, 5}), cv::Vec3d(12, -8, 760)};
  ceres::RotationMatrixToAngleAxis(
      ceres::RowMajorAdapter3x3(static_cast<const double*>(s.right_from_model.R.val)), s.pose);
  for (int i = 0; i < 3; ++i) s.pose[3 + i] = s.right_from_model.t[i];
  return s;
}

cv::Matx33d cam_R(const StereoRig& rig, Camera c) {
  return c == Camera::kLeft ? rig.R : cv::Matx33d::eye();
}
cv::Vec3d cam_t(const StereoRig& rig, Camera c) {
  return c == Camera::kLeft ? rig.T : cv::Vec3d(0, 0, 0);
}

TEST(BaReprojectionError, EqualsThePixelDifferenceWithoutDistortion) {
  for (bool skew : {false, true}) {
    OneObservation s = make_observation(false);
    if (skew) s.rig.right.K(0, 1) = s.rig.left.K(0, 1) = 3.0;
    const cv::Vec3d X(s.X[0], s.X[1], s.X[2]);
    for (Camera c : {Camera::kRight, Camera::kLeft}) {
      cv::Point2d predicted;
      ASSERT_TRUE(project(s.rig, c, s.right_from_model.apply(X), &predicted));
      const cv::Point2d measured = predicted + cv::Point2d(4.5, -2.25);
      const CameraIntrinsics& cam = intrinsics(s.rig, c);
      const BaReprojectionError f(undistort_to_normalized(cam, measured), cam.K, cam_R(s.rig, c),
                                  cam_t(s.rig, c));
      double r[2];
      ASSERT_TRUE(f(s.pose, s.X, r));
      EXPECT_NEAR(r[0], predicted.x - measured.x, 1e-8) << (skew ? "skew" : "no skew");
      EXPECT_NEAR(r[1], predicted.y - measured.y, 1e-8);
    }
  }
}

TEST(BaReprojectionError, ZeroAtTheTruthWithDistortionAndCloseToPixelsNearIt) {
  const OneObservation s = make_observation(true);
  const cv::Vec3d X(s.X[0], s.X[1], s.X[2]);
  for (Camera c : {Camera::kRight, Camera::kLeft}) {
    cv::Point2d predicted;
    ASSERT_TRUE(project(s.rig, c, s.right_from_model.apply(X), &predicted));
    const CameraIntrinsics& cam = intrinsics(s.rig, c);
    const BaReprojectionError exact(undistort_to_normalized(cam, predicted), cam.K, cam_R(s.rig, c),
                                    cam_t(s.rig, c));
    double r[2];
    ASSERT_TRUE(exact(s.pose, s.X, r));
    EXPECT_NEAR(r[0], 0, 1e-8);
    EXPECT_NEAR(r[1], 0, 1e-8);
    // 2 px off: undistorted pixels differ from distorted ones by the distortion's local scale,
    // a few % on this rig.
    const cv::Point2d measured = predicted + cv::Point2d(2, 0);
    const BaReprojectionError off(undistort_to_normalized(cam, measured), cam.K, cam_R(s.rig, c),
                                  cam_t(s.rig, c));
    ASSERT_TRUE(off(s.pose, s.X, r));
    EXPECT_NEAR(r[0], -2.0, 0.1);
    EXPECT_NEAR(r[1], 0.0, 0.1);
  }
}

TEST(BaReprojectionError, RejectsPointsBehindTheCamera) {
  OneObservation s = make_observation(false);
  s.pose[5] = -500;  // the head behind the rig
  const BaReprojectionError f({0, 0}, s.rig.right.K, cv::Matx33d::eye(), cv::Vec3d(0, 0, 0));
  double r[2];
  EXPECT_FALSE(f(s.pose, s.X, r));
}

TEST(BaReprojectionError, AutoDiffJacobianMatchesCentralDifferences) {
  const OneObservation s = make_observation(true);
  const CameraIntrinsics& cam = s.rig.left;
  const std::unique_ptr<ceres::CostFunction> cost(
      BaReprojectionError::Create({0.01, -0.02}, cam.K, s.rig.R, s.rig.T));
  double pose[6], X[3];
  std::copy(s.pose, s.pose + 6, pose);
  std::copy(s.X, s.X + 3, X);
  double* params[2] = {pose, X};
  double r[2], J_pose[12], J_X[6];
  double* jac[2] = {J_pose, J_X};
  ASSERT_TRUE(cost->Evaluate(params, r, jac));
  auto numeric = [&](double* p, int i, int row) {
    const double h = 1e-6, keep = p[i];
    double rp[2], rm[2];
    p[i] = keep + h;
    cost->Evaluate(params, rp, nullptr);
    p[i] = keep - h;
    cost->Evaluate(params, rm, nullptr);
    p[i] = keep;
    return (rp[row] - rm[row]) / (2 * h);
  };
  for (int row = 0; row < 2; ++row) {
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(J_pose[row * 6 + i], numeric(pose, i, row),
                  1e-3 * (1 + std::abs(J_pose[row * 6 + i])));
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(J_X[row * 3 + i], numeric(X, i, row), 1e-4 * (1 + std::abs(J_X[row * 3 + i])));
  }
}

}  // namespace
}  // namespace gazeflow
