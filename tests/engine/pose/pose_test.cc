// Pose algebra and the right <-> left camera conversion (eq. 5.14) against the rig projection.
#include "engine/pose/pose.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

using testing::converged_rig;
using testing::head_pose;

double max_abs_diff(const Pose& a, const Pose& b) {
  double d = cv::norm(a.t - b.t, cv::NORM_INF);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a.R(r, c) - b.R(r, c)));
  return d;
}

TEST(Pose, ComposeWithInverseIsIdentity) {
  const Pose p = head_pose(25, -10, 5, {12, -30, 700});
  EXPECT_LT(max_abs_diff(compose(p, inverse(p)), Pose{}), 1e-12);
  EXPECT_LT(max_abs_diff(compose(inverse(p), p), Pose{}), 1e-12);
}

TEST(Pose, ComposeAppliesRightToLeft) {
  const Pose a = head_pose(10, 20, -5, {1, 2, 3}), b = head_pose(-30, 4, 8, {-7, 50, 600});
  const cv::Vec3d X(11, -22, 33);
  EXPECT_LT(cv::norm(compose(a, b).apply(X) - a.apply(b.apply(X))), 1e-12);
}

TEST(Pose, LeftRightRoundTrip) {
  const StereoRig rig = converged_rig();
  const Pose right_from_model = head_pose(35, 12, -8);
  const Pose left_from_model = to_left_camera(right_from_model, rig);
  EXPECT_LT(max_abs_diff(to_right_camera(left_from_model, rig), right_from_model), 1e-12);
  EXPECT_LT(max_abs_diff(to_left_camera(to_right_camera(left_from_model, rig), rig),
                         left_from_model), 1e-12);
  // The two poses differ: the conversion is not the identity.
  EXPECT_GT(max_abs_diff(left_from_model, right_from_model), 1.0);
}

TEST(Pose, LeftPoseAgreesWithRigProjection) {
  const StereoRig rig = converged_rig();
  const Pose right_from_model = head_pose(-20, 5, 3);
  const Pose left_from_model = to_left_camera(right_from_model, rig);
  const cv::Matx34d P = rig.projection_left();
  for (const cv::Point3d& X : testing::face_points()) {
    const cv::Vec3d Xr = right_from_model.apply(cv::Vec3d(X.x, X.y, X.z));
    const cv::Vec3d h = P * cv::Vec4d(Xr[0], Xr[1], Xr[2], 1.0);
    cv::Point2d x;
    ASSERT_TRUE(project_normalized(left_from_model, X, &x));
    const cv::Point2d px(rig.left.K(0, 0) * x.x + rig.left.K(0, 2),
                         rig.left.K(1, 1) * x.y + rig.left.K(1, 2));
    EXPECT_NEAR(px.x, h[0] / h[2], 1e-9);
    EXPECT_NEAR(px.y, h[1] / h[2], 1e-9);
  }
}

TEST(Pose, ProjectRejectsPointsBehindCamera) {
  cv::Point2d x;
  EXPECT_FALSE(project_normalized(Pose{}, cv::Point3d(0, 0, -5), &x));
  EXPECT_TRUE(project_normalized(Pose{}, cv::Point3d(2, 4, 2), &x));
  EXPECT_DOUBLE_EQ(x.x, 1.0);
  EXPECT_DOUBLE_EQ(x.y, 2.0);
}

TEST(Pose, NearestRotationIsOrthonormal) {
  const cv::Matx33d R = rotation_from_ypr({30, 10, -20});
  cv::Matx33d M = R * 1.1;  // scaled and perturbed
  M(0, 1) += 0.05;
  const cv::Matx33d Q = nearest_rotation(M);
  EXPECT_LT(cv::norm(Q * Q.t() - cv::Matx33d::eye()), 1e-12);
  EXPECT_NEAR(cv::determinant(Q), 1.0, 1e-12);
  EXPECT_LT(rotation_angle_deg(Q, R), 3.0);
  EXPECT_LT(cv::norm(nearest_rotation(R) - R), 1e-12);
}

TEST(CameraPoints, NormalizeInvertsTheIntrinsics) {
  CameraIntrinsics K = testing::camera_intrinsics();
  K.D = cv::Matx<double, 1, 5>(-0.2, 0.05, 0.001, -0.002, 0.0);
  // Distort known normalized points with OpenCV's model, then undo them.
  const std::vector<cv::Point2d> truth = {{0.1, -0.05}, {-0.2, 0.15}, {0.0, 0.0}, {0.25, 0.2}};
  std::vector<cv::Point3d> X;
  for (const auto& p : truth) X.emplace_back(p.x, p.y, 1.0);
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(X, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cv::Mat(K.K), cv::Mat(K.D), pixels);
  const std::vector<cv::Point2d> n = normalize_points(pixels, K);
  ASSERT_EQ(n.size(), truth.size());
  for (size_t i = 0; i < n.size(); ++i) {
    EXPECT_NEAR(n[i].x, truth[i].x, 1e-5);
    EXPECT_NEAR(n[i].y, truth[i].y, 1e-5);
  }
  EXPECT_DOUBLE_EQ(focal_px(K), testing::kFocalPx);
  EXPECT_TRUE(normalize_points({}, K).empty());
}

}  // namespace
}  // namespace gazeflow
