// Per-camera robust pose (§5.3.3): RANSAC with 7-point POSIT / LM hypotheses on 30% gross
// outliers, inlier masks against the truth, determinism, the predicted-pose path and failures.
#include "engine/pose/pose_estimator.h"

#include <gtest/gtest.h>

#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

using testing::face_points;
using testing::head_pose;

class PoseEstimatorTest : public ::testing::TestWithParam<PoseSolver> {
 protected:
  CameraPoseOptions options() const {
    CameraPoseOptions o;
    o.solver = GetParam();
    return o;
  }
};

std::string solver_name(const ::testing::TestParamInfo<PoseSolver>& info) {
  return info.param == PoseSolver::kLm ? "Lm" : "Posit";
}

TEST_P(PoseEstimatorTest, RejectsThirtyPercentOutliers) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(21), rng(1);
  int mask_mismatches = 0;
  double worst_rot = 0;
  const int kTrials = 20;
  for (int k = 0; k < kTrials; ++k) {
    const Pose truth =
        head_pose(testing::uniform(data_rng, -40, 40), testing::uniform(data_rng, -20, 20),
                  testing::uniform(data_rng, -10, 10));
    const auto v = testing::make_view(face_points(), truth, rig.right, 0.5, 0.3, data_rng);
    const CameraPoseResult r = estimate_camera_pose(v.obs, options(), rng);
    ASSERT_TRUE(r.success) << "trial " << k;
    EXPECT_EQ(r.num_points, 30);
    for (size_t i = 0; i < v.truth_inlier.size(); ++i)
      mask_mismatches += r.inlier_mask[i] != v.truth_inlier[i];
    worst_rot = std::max(worst_rot, rotation_angle_deg(r.cam_from_model.R, truth.R));
    EXPECT_LT(testing::translation_error_mm(r.cam_from_model, truth), 30.0);
    EXPECT_LT(r.mean_reproj_px, 1.5);
    EXPECT_GT(r.confidence, 0.3);
    EXPECT_LE(r.confidence, 0.7 + 1e-9);  // at most the inlier ratio
    EXPECT_GT(r.ransac_iterations, 0);
    EXPECT_LE(r.ransac_iterations, options().ransac.max_iterations);
  }
  // 20 x 30 labels; outliers are >= 20 px off, inliers within 6 sigma of the 3 px threshold.
  EXPECT_LE(mask_mismatches, 2);
  EXPECT_LT(worst_rot, GetParam() == PoseSolver::kLm ? 1.5 : 3.0);
}

TEST_P(PoseEstimatorTest, ExactDataGivesExactPose) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(22), rng(2);
  const Pose truth = head_pose(30, 10, -5);
  const auto v = testing::make_view(face_points(), truth, rig.right, 0.0, 0.3, data_rng);
  const CameraPoseResult r = estimate_camera_pose(v.obs, options(), rng);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.inlier_mask, v.truth_inlier);
  EXPECT_LT(cv::norm(r.cam_from_model.R - truth.R, cv::NORM_INF), 1e-6);
  EXPECT_LT(cv::norm(r.cam_from_model.t - truth.t, cv::NORM_INF), 1e-6);
}

TEST_P(PoseEstimatorTest, SameSeedSameResult) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(23);
  const auto v = testing::make_view(face_points(), head_pose(-25, 5, 5), rig.right, 0.5, 0.3,
                                    data_rng);
  std::mt19937 a(7), b(7);
  const CameraPoseResult ra = estimate_camera_pose(v.obs, options(), a);
  const CameraPoseResult rb = estimate_camera_pose(v.obs, options(), b);
  EXPECT_EQ(ra.cam_from_model.R, rb.cam_from_model.R);
  EXPECT_EQ(ra.cam_from_model.t, rb.cam_from_model.t);
  EXPECT_EQ(ra.inlier_mask, rb.inlier_mask);
  EXPECT_EQ(ra.ransac_iterations, rb.ransac_iterations);
  EXPECT_EQ(ra.mean_reproj_px, rb.mean_reproj_px);
}

TEST_P(PoseEstimatorTest, TooFewPointsFails) {
  CameraObservations obs;
  const std::vector<cv::Point3d> all = face_points();
  obs.model_points = {all.begin(), all.begin() + 6};
  obs.normalized_points.assign(6, cv::Point2d(0, 0));
  obs.focal_px = testing::kFocalPx;
  std::mt19937 rng(3);
  const CameraPoseResult r = estimate_camera_pose(obs, options(), rng);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.num_inliers, 0);
  CameraObservations empty;
  EXPECT_FALSE(estimate_camera_pose(empty, options(), rng).success);
  // Enough points but no pixel scale: refused, not a crash.
  std::mt19937 data_rng(25);
  auto v = testing::make_view(all, head_pose(0, 0, 0), testing::camera_intrinsics(), 0.0, 0.0,
                              data_rng);
  v.obs.focal_px = 0;
  EXPECT_FALSE(estimate_camera_pose(v.obs, options(), rng).success);
}

INSTANTIATE_TEST_SUITE_P(Solvers, PoseEstimatorTest,
                         ::testing::Values(PoseSolver::kLm, PoseSolver::kPosit), solver_name);

TEST(PoseEstimator, PredictedPoseSeedsLmHypotheses) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(24), rng(4);
  const Pose truth = head_pose(45, -10, 8);
  const auto v = testing::make_view(face_points(), truth, rig.right, 0.5, 0.3, data_rng);
  const Pose predicted{rotation_from_ypr({3, -2, 1}) * truth.R, truth.t + cv::Vec3d(5, -5, 15)};
  const CameraPoseResult r = estimate_camera_pose(v.obs, CameraPoseOptions{}, rng, &predicted);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.inlier_mask, v.truth_inlier);
  EXPECT_LT(rotation_angle_deg(r.cam_from_model.R, truth.R), 1.0);
}

TEST(PoseEstimator, OptionsCheck) {
  EXPECT_TRUE(CameraPoseOptions{}.Check().ok());
  CameraPoseOptions o;
  o.ransac.max_residual = 0;
  EXPECT_NE(o.Check().message().find("RansacOptions"), std::string::npos);
  o = CameraPoseOptions{};
  o.final_lm.irls_rounds = 0;
  EXPECT_FALSE(o.Check().ok());
  o = CameraPoseOptions{};
  o.final_rounds = -1;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazeflow
