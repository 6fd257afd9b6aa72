// LM pose refinement (§5.3.2, eq. 5.15): exact recovery from a distant start, the ML error
// bound under 0.5 px noise, Huber refinement with a few outliers, and the stereo variant.
#include "engine/pose/lm_pose.h"

#include <gtest/gtest.h>

#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

using testing::face_points;
using testing::head_pose;

TEST(LmPose, RecoversExactPoseFromDistantStart) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 rng(3);
  for (const Pose& truth : {head_pose(0, 0, 0), head_pose(40, -15, 10), head_pose(-55, 20, -5)}) {
    const auto v = testing::make_view(face_points(), truth, rig.right, 0.0, 0.0, rng);
    // 15 deg and 40 mm away from the truth.
    Pose est{rotation_from_ypr({12, -8, 4}) * truth.R, truth.t + cv::Vec3d(25, -20, 25)};
    LmPoseSummary s;
    ASSERT_TRUE(refine_pose_lm(v.obs.model_points, v.obs.normalized_points, v.obs.focal_px,
                               LmPoseOptions{}, &est, &s));
    EXPECT_GT(s.initial_rms_px, 10.0);
    EXPECT_LT(s.final_rms_px, 1e-6);
    EXPECT_EQ(s.num_observations, 30);
    EXPECT_LT(cv::norm(est.R - truth.R, cv::NORM_INF), 1e-6);
    EXPECT_LT(cv::norm(est.t - truth.t, cv::NORM_INF), 1e-6);
  }
}

// Under Gaussian pixel noise LM is the ML estimator: its error has covariance
// sigma^2 (J^T J)^-1 to first order, so E|err|^2 = trace. Averaged over 50 trials the RMS error
// must lie within 30% of sqrt(trace) (the sampling spread of a 150-dof chi^2 is ~8%).
TEST(LmPose, NoisyPoseMatchesFirstOrderCovariance) {
  const StereoRig rig = testing::converged_rig();
  const std::vector<cv::Point3d> model = face_points();
  std::mt19937 rng(4);
  double rot2 = 0, tra2 = 0, rot_pred2 = 0, tra_pred2 = 0;
  const int kTrials = 50;
  for (int k = 0; k < kTrials; ++k) {
    const Pose truth = head_pose(testing::uniform(rng, -40, 40), testing::uniform(rng, -20, 20),
                                 testing::uniform(rng, -10, 10));
    const auto v = testing::make_view(model, truth, rig.right, 0.5, 0.0, rng);
    Pose est = truth;
    est.t += cv::Vec3d(5, 5, -20);
    ASSERT_TRUE(refine_pose_lm(v.obs.model_points, v.obs.normalized_points, v.obs.focal_px,
                               LmPoseOptions{}, &est));
    const std::vector<PoseView> views = {
        {Pose{}, v.obs.focal_px, &v.obs.model_points, &v.obs.normalized_points, nullptr}};
    const auto sigma = testing::pose_sigma(views, truth, 0.5);
    const double r = rotation_angle_deg(est.R, truth.R) * testing::kPi / 180.0;
    const double t = testing::translation_error_mm(est, truth);
    rot2 += r * r;
    tra2 += t * t;
    rot_pred2 += sigma.rotation_rad * sigma.rotation_rad;
    tra_pred2 += sigma.translation_mm * sigma.translation_mm;
  }
  RecordProperty("rms_over_predicted_rotation", std::to_string(std::sqrt(rot2 / rot_pred2)));
  RecordProperty("rms_over_predicted_translation", std::to_string(std::sqrt(tra2 / tra_pred2)));
  RecordProperty("predicted_rotation_deg",
                 std::to_string(std::sqrt(rot_pred2 / kTrials) * 180.0 / testing::kPi));
  EXPECT_NEAR(std::sqrt(rot2 / rot_pred2), 1.0, 0.3);
  EXPECT_NEAR(std::sqrt(tra2 / tra_pred2), 1.0, 0.3);
}

TEST(LmPose, HuberRefinementResistsAFewOutliers) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 rng(6);
  const Pose truth = head_pose(25, 10, -5);
  const auto v = testing::make_view(face_points(), truth, rig.right, 0.5, 0.1, rng);
  Pose plain = truth, robust = truth;
  LmPoseOptions robust_opts;
  robust_opts.huber_px = 1.0;
  robust_opts.irls_rounds = 5;
  ASSERT_TRUE(refine_pose_lm(v.obs.model_points, v.obs.normalized_points, v.obs.focal_px,
                             LmPoseOptions{}, &plain));
  ASSERT_TRUE(refine_pose_lm(v.obs.model_points, v.obs.normalized_points, v.obs.focal_px,
                             robust_opts, &robust));
  EXPECT_LT(rotation_angle_deg(robust.R, truth.R), 0.5 * rotation_angle_deg(plain.R, truth.R));
}

TEST(LmPose, MaskAndTooFewObservations) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 rng(7);
  const Pose truth = head_pose(-10, 0, 0);
  const auto v = testing::make_view(face_points(), truth, rig.right, 0.0, 0.0, rng);
  std::vector<char> mask(30, 0);
  mask[0] = mask[1] = 1;
  Pose est = truth;
  est.t[2] += 10;
  const Pose before = est;
  EXPECT_FALSE(refine_pose_lm(v.obs.model_points, v.obs.normalized_points, v.obs.focal_px,
                              LmPoseOptions{}, &est, nullptr, &mask));
  EXPECT_EQ(est.t, before.t);
}

TEST(LmPose, StereoViewsRecoverExactPose) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 rng(8);
  const Pose truth = head_pose(30, -10, 5);
  const auto r = testing::make_view(face_points(), truth, rig.right, 0.0, 0.0, rng);
  const auto l = testing::make_view(face_points(), to_left_camera(truth, rig), rig.left, 0.0, 0.0,
                                    rng);
  const std::vector<PoseView> views = {
      {Pose{}, r.obs.focal_px, &r.obs.model_points, &r.obs.normalized_points, nullptr},
      {left_from_right(rig), l.obs.focal_px, &l.obs.model_points, &l.obs.normalized_points,
       nullptr}};
  Pose est = head_pose(20, -5, 0, {-80, 10, 700});
  LmPoseSummary s;
  ASSERT_TRUE(refine_pose_lm(views, LmPoseOptions{}, &est, &s));
  EXPECT_EQ(s.num_observations, 60);
  EXPECT_LT(cv::norm(est.R - truth.R, cv::NORM_INF), 1e-6);
  EXPECT_LT(cv::norm(est.t - truth.t, cv::NORM_INF), 1e-6);
}

TEST(LmPose, OptionsCheck) {
  EXPECT_TRUE(LmPoseOptions{}.Check().ok());
  LmPoseOptions o;
  o.huber_px = -1;
  EXPECT_NE(o.Check().message().find("huber_px"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
