// POSIT (§5.3.1): exact recovery, behaviour under 0.5 px noise against the first-order bound,
// and refusal of degenerate input.
#include "engine/pose/posit.h"

#include <gtest/gtest.h>

#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

using testing::face_points;
using testing::head_pose;

TEST(Posit, RecoversExactPose) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 rng(1);
  for (const Pose& truth : {head_pose(0, 0, 0), head_pose(35, -15, 10), head_pose(-50, 20, -5),
                            head_pose(10, 5, 30, {60, -40, 900})}) {
    const auto v = testing::make_view(face_points(), truth, rig.right, 0.0, 0.0, rng);
    Pose est;
    PositSummary s;
    ASSERT_TRUE(posit(v.obs.model_points, v.obs.normalized_points, PositOptions{}, &est, &s));
    EXPECT_TRUE(s.converged);
    EXPECT_LT(s.iterations, 40);
    EXPECT_LT(cv::norm(est.R - truth.R, cv::NORM_INF), 1e-6);
    EXPECT_LT(cv::norm(est.t - truth.t, cv::NORM_INF), 1e-6);
  }
}

TEST(Posit, NoisyPoseWithinFirstOrderBound) {
  // POSIT is not the maximum-likelihood estimator, so its spread exceeds the ML covariance
  // sigma^2 (J^T J)^-1; we allow 4x the ML standard deviation on average over 50 trials.
  const StereoRig rig = testing::converged_rig();
  const std::vector<cv::Point3d> model = face_points();
  std::mt19937 rng(2);
  double rot = 0, tra = 0, rot_bound = 0, tra_bound = 0;
  const int kTrials = 50;
  for (int k = 0; k < kTrials; ++k) {
    const Pose truth = head_pose(testing::uniform(rng, -40, 40), testing::uniform(rng, -20, 20),
                                 testing::uniform(rng, -10, 10));
    const auto v = testing::make_view(model, truth, rig.right, 0.5, 0.0, rng);
    Pose est;
    ASSERT_TRUE(posit(v.obs.model_points, v.obs.normalized_points, PositOptions{}, &est));
    const std::vector<PoseView> views = {
        {Pose{}, v.obs.focal_px, &v.obs.model_points, &v.obs.normalized_points, nullptr}};
    const auto sigma = testing::pose_sigma(views, truth, 0.5);
    rot += rotation_angle_deg(est.R, truth.R) / kTrials;
    tra += testing::translation_error_mm(est, truth) / kTrials;
    rot_bound += 4.0 * sigma.rotation_rad * 180.0 / testing::kPi / kTrials;
    tra_bound += 4.0 * sigma.translation_mm / kTrials;
  }
  RecordProperty("mean_rotation_error_deg", std::to_string(rot));
  EXPECT_LT(rot, rot_bound);
  EXPECT_LT(tra, tra_bound);
  EXPECT_GT(rot, 0.0);
}

TEST(Posit, RejectsDegenerateInput) {
  Pose est;
  const std::vector<cv::Point3d> three = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}};
  const std::vector<cv::Point2d> x3 = {{0, 0}, {0.01, 0}, {0, 0.01}};
  EXPECT_FALSE(posit(three, x3, PositOptions{}, &est));
  // Coplanar points: this non-coplanar POSIT refuses them.
  std::vector<cv::Point3d> planar;
  std::vector<cv::Point2d> xp;
  for (int i = 0; i < 8; ++i) {
    planar.emplace_back(10.0 * (i % 3), 7.0 * (i / 3), 0.0);
    cv::Point2d x;
    project_normalized(head_pose(10, 5, 0, {0, 0, 700}), planar.back(), &x);
    xp.push_back(x);
  }
  EXPECT_FALSE(posit(planar, xp, PositOptions{}, &est));
  // Mismatched sizes.
  EXPECT_FALSE(posit(face_points(), x3, PositOptions{}, &est));
}

TEST(Posit, OptionsCheck) {
  EXPECT_TRUE(PositOptions{}.Check().ok());
  PositOptions o;
  o.max_iterations = 0;
  EXPECT_NE(o.Check().message().find("max_iterations"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
