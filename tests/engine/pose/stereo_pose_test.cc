// Two-camera pose (§5.3.3): eq. 5.14 conversion, eq. 5.18-5.19 inlier-weighted fusion, the
// In_min drop of a degraded camera, and the joint stereo LM compared with the thesis fusion.
#include "engine/pose/stereo_pose.h"

#include <gtest/gtest.h>

#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

using testing::face_points;
using testing::head_pose;

TEST(FusePoses, WeightsByOwnInliers) {
  const Pose a = head_pose(10, 0, 0, {0, 0, 700}), b = head_pose(20, 0, 0, {30, 0, 760});
  const Pose f = fuse_poses(a, 20, b, 10);
  // Same-axis rotations: the chordal mean of two yaws is the weighted yaw for small gaps.
  EXPECT_NEAR(ypr_from_rotation(f.R).yaw_deg, 10.0 + 10.0 / 3.0, 0.05);
  EXPECT_LT(cv::norm(f.t - cv::Vec3d(10, 0, 720)), 1e-12);
  EXPECT_LT(cv::norm(f.R * f.R.t() - cv::Matx33d::eye()), 1e-12);
  const Pose g = fuse_poses(a, 10, b, 0);
  EXPECT_LT(cv::norm(g.R - a.R, cv::NORM_INF), 1e-12);
  EXPECT_EQ(g.t, a.t);
}

struct StereoScene {
  testing::SyntheticView right, left;
};

StereoScene make_scene(const Pose& truth, double left_outliers, std::mt19937& rng) {
  const StereoRig rig = testing::converged_rig();
  return {testing::make_view(face_points(), truth, rig.right, 0.5, 0.3, rng),
          testing::make_view(face_points(), to_left_camera(truth, rig), rig.left, 0.5,
                             left_outliers, rng)};
}

TEST(StereoPose, BothCamerasAreFused) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(31), rng(1);
  const Pose truth = head_pose(20, -5, 3);
  const StereoScene s = make_scene(truth, 0.3, data_rng);
  const StereoPoseResult r =
      estimate_stereo_pose(rig, s.right.obs, s.left.obs, StereoPoseOptions{}, rng);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(r.used_right);
  EXPECT_TRUE(r.used_left);
  EXPECT_EQ(r.right.inlier_mask, s.right.truth_inlier);
  EXPECT_EQ(r.left.inlier_mask, s.left.truth_inlier);
  EXPECT_EQ(r.num_inliers, 42);
  const Pose expected = fuse_poses(r.right.cam_from_model, r.right.num_inliers,
                                   to_right_camera(r.left.cam_from_model, rig),
                                   r.left.num_inliers);
  EXPECT_LT(cv::norm(r.right_from_model.R - expected.R, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(r.right_from_model.t - expected.t), 1e-9);
  EXPECT_LT(rotation_angle_deg(r.right_from_model.R, truth.R), 1.0);
  EXPECT_LT(r.mean_reproj_px, 2.0);
  EXPECT_GT(r.confidence, 0.3);

  // From a predicted pose (the tracker's), converted to the left camera for its hypotheses.
  const Pose predicted{rotation_from_ypr({2, 1, -1}) * truth.R, truth.t + cv::Vec3d(4, -3, 10)};
  std::mt19937 rng2(1);
  const StereoPoseResult p =
      estimate_stereo_pose(rig, s.right.obs, s.left.obs, StereoPoseOptions{}, rng2, &predicted);
  ASSERT_TRUE(p.success);
  EXPECT_EQ(p.left.inlier_mask, s.left.truth_inlier);
  EXPECT_LT(rotation_angle_deg(p.right_from_model.R, r.right_from_model.R), 0.05);
}

TEST(StereoPose, DegradedCameraBelowInMinIsDropped) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(32);
  const Pose truth = head_pose(-15, 8, -4);
  // 22 of 30 left points are gross outliers: at most 8 inliers < In_min = 10.
  const StereoScene s = make_scene(truth, 22.0 / 30.0, data_rng);
  StereoPoseOptions o;
  std::mt19937 rng(2);
  const StereoPoseResult r = estimate_stereo_pose(rig, s.right.obs, s.left.obs, o, rng);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(r.used_right);
  EXPECT_FALSE(r.used_left);
  EXPECT_LT(r.left.num_inliers, o.min_inliers);
  EXPECT_EQ(r.right_from_model.R, r.right.cam_from_model.R);
  EXPECT_EQ(r.right_from_model.t, r.right.cam_from_model.t);
  EXPECT_EQ(r.num_inliers, r.right.num_inliers);
  EXPECT_LT(rotation_angle_deg(r.right_from_model.R, truth.R), 1.0);

  // The same scene with the cameras swapped: the left camera alone, converted by eq. 5.14.
  std::mt19937 rng2(2);
  CameraObservations no_right;
  const StereoPoseResult l =
      estimate_stereo_pose(rig, no_right, make_scene(truth, 0.3, data_rng).left.obs, o, rng2);
  ASSERT_TRUE(l.success);
  EXPECT_FALSE(l.used_right);
  EXPECT_TRUE(l.used_left);
  const Pose expected = to_right_camera(l.left.cam_from_model, rig);
  EXPECT_LT(cv::norm(l.right_from_model.R - expected.R, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(l.right_from_model.t - expected.t, cv::NORM_INF), 1e-9);
  EXPECT_LT(rotation_angle_deg(l.right_from_model.R, truth.R), 1.0);
}

TEST(StereoPose, NoUsableCameraFails) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(33), rng(3);
  const StereoScene s = make_scene(head_pose(0, 0, 0), 0.8, data_rng);
  CameraObservations none;
  const StereoPoseResult r = estimate_stereo_pose(rig, none, s.left.obs, StereoPoseOptions{}, rng);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.used_right);
  EXPECT_FALSE(r.used_left);
}

TEST(StereoPose, SameSeedSameResult) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(34);
  const StereoScene s = make_scene(head_pose(30, 0, 0), 0.3, data_rng);
  std::mt19937 a(5), b(5);
  const auto ra = estimate_stereo_pose(rig, s.right.obs, s.left.obs, StereoPoseOptions{}, a);
  const auto rb = estimate_stereo_pose(rig, s.right.obs, s.left.obs, StereoPoseOptions{}, b);
  EXPECT_EQ(ra.right_from_model.R, rb.right_from_model.R);
  EXPECT_EQ(ra.right_from_model.t, rb.right_from_model.t);
  EXPECT_EQ(ra.left.inlier_mask, rb.left.inlier_mask);
}

// The joint LM uses the known baseline, so depth (t_z) is triangulated instead of inferred from
// the face's apparent size: over 40 noisy frames its translation error must be clearly smaller
// than the thesis fusion's (measured: 0.22 vs 0.36 mm), its rotation error no worse (within 2%).
TEST(StereoPose, JointLmBeatsInlierWeightedFusion) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(35);
  StereoPoseOptions weighted, joint;
  joint.fusion = StereoFusion::kJointLm;
  double rot_w = 0, rot_j = 0, tra_w = 0, tra_j = 0;
  const int kTrials = 40;
  for (int k = 0; k < kTrials; ++k) {
    const Pose truth =
        head_pose(testing::uniform(data_rng, -40, 40), testing::uniform(data_rng, -20, 20),
                  testing::uniform(data_rng, -10, 10));
    const StereoScene s = make_scene(truth, 0.3, data_rng);
    std::mt19937 ra(k), rb(k);
    const auto w = estimate_stereo_pose(rig, s.right.obs, s.left.obs, weighted, ra);
    const auto j = estimate_stereo_pose(rig, s.right.obs, s.left.obs, joint, rb);
    ASSERT_TRUE(w.success && j.success);
    rot_w += rotation_angle_deg(w.right_from_model.R, truth.R) / kTrials;
    rot_j += rotation_angle_deg(j.right_from_model.R, truth.R) / kTrials;
    tra_w += testing::translation_error_mm(w.right_from_model, truth) / kTrials;
    tra_j += testing::translation_error_mm(j.right_from_model, truth) / kTrials;
  }
  RecordProperty("rotation_deg_weighted", std::to_string(rot_w));
  RecordProperty("rotation_deg_joint", std::to_string(rot_j));
  RecordProperty("translation_mm_weighted", std::to_string(tra_w));
  RecordProperty("translation_mm_joint", std::to_string(tra_j));
  std::printf("mean error over %d frames: weighted %.3f deg %.2f mm, joint %.3f deg %.2f mm\n",
              kTrials, rot_w, tra_w, rot_j, tra_j);
  EXPECT_LT(tra_j, 0.8 * tra_w);
  EXPECT_LT(rot_j, 1.02 * rot_w);
}

// A talking mouth: a few points move 2 px (inside the 3 px RANSAC threshold) against the
// rest, which agree within 0.2 px. The adaptive gate keeps them out of the final solve.
TEST(StereoPose, AdaptiveGateLeavesOutPointsThatMoveAgainstTheRest) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(36);
  const Pose truth = head_pose(5, -8, 2);
  auto view = [&](const Pose& p, const CameraIntrinsics& K) {
    testing::SyntheticView v = testing::make_view(face_points(), p, K, 0.2, 0, data_rng);
    for (int i : {1, 2, 3, 4, 7, 8}) v.pixels[i].y += 2.0;  // the lower face moves down
    v.obs.normalized_points = normalize_points(v.pixels, K);
    return v;
  };
  const testing::SyntheticView r = view(truth, rig.right), l = view(to_left_camera(truth, rig), rig.left);
  StereoPoseOptions plain;
  plain.fusion = StereoFusion::kJointLm;
  StereoPoseOptions gated = plain;
  gated.adaptive_inlier_factor = 3;
  std::mt19937 a(7), b(7);
  const auto p = estimate_stereo_pose(rig, r.obs, l.obs, plain, a);
  const auto g = estimate_stereo_pose(rig, r.obs, l.obs, gated, b);
  ASSERT_TRUE(p.success && g.success);
  const double err_plain = rotation_angle_deg(p.right_from_model.R, truth.R);
  const double err_gated = rotation_angle_deg(g.right_from_model.R, truth.R);
  std::printf("rotation error: 3 px threshold only %.3f deg, adaptive gate %.3f deg\n", err_plain,
              err_gated);
  EXPECT_LT(err_gated, 0.5 * err_plain);
  EXPECT_FALSE(StereoPoseOptions{[] {
                 StereoPoseOptions o;
                 o.adaptive_inlier_factor = -1;
                 return o;
               }()}
                   .Check()
                   .ok());
}

// Camera weights (§5.3, pose mainly from the tracking camera): a camera whose points are
// biased counts less when its weight is low.
TEST(StereoPose, CameraWeightsFavourTheTrustedCamera) {
  const StereoRig rig = testing::converged_rig();
  std::mt19937 data_rng(37);
  const Pose truth = head_pose(25, 0, 0);
  const testing::SyntheticView r = testing::make_view(face_points(), truth, rig.right, 0.2, 0, data_rng);
  // The left camera's textures matched as if the head were turned 1 deg further.
  const testing::SyntheticView l = testing::make_view(
      face_points(), to_left_camera(head_pose(26, 0, 0), rig), rig.left, 0.2, 0, data_rng);
  StereoPoseOptions o;
  o.fusion = StereoFusion::kJointLm;
  const double equal[2] = {1, 1}, trust_right[2] = {1, 0.05};
  std::mt19937 a(8), b(8);
  const auto e = estimate_stereo_pose(rig, r.obs, l.obs, o, a, nullptr, equal);
  const auto t = estimate_stereo_pose(rig, r.obs, l.obs, o, b, nullptr, trust_right);
  ASSERT_TRUE(e.success && t.success);
  EXPECT_LT(rotation_angle_deg(t.right_from_model.R, truth.R),
            0.5 * rotation_angle_deg(e.right_from_model.R, truth.R));
}

TEST(StereoPose, OptionsCheck) {
  EXPECT_TRUE(StereoPoseOptions{}.Check().ok());
  StereoPoseOptions o;
  o.min_inliers = 3;
  EXPECT_NE(o.Check().message().find("min_inliers"), std::string::npos);
  o = StereoPoseOptions{};
  o.camera.posit.epsilon_tolerance = 0;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazeflow
