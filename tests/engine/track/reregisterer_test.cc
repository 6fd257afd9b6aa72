// Re-registering (§5.2): the thesis' mixed-view moments (eq. 5.9-5.11) and the fixed step;
// textures cut at the model projection, one per feature and frame, bounded clusters.
#include "engine/track/reregisterer.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "engine/geometry/rotation.h"
#include "tests/engine/track/track_fixture.h"

namespace gazeflow {
namespace {

StereoFrame gradient_frame(const StereoRig& rig, int index) {
  StereoFrame f;
  f.index = index;
  f.right.create(rig.image_height, rig.image_width, CV_8UC1);
  for (int y = 0; y < f.right.rows; ++y)
    for (int x = 0; x < f.right.cols; ++x) f.right.at<uint8_t>(y, x) = (x * 7 + y * 13) % 251;
  f.left = 255 - f.right;
  return f;
}

Pose at(const FaceModel& m, double yaw, double pitch = 0) {
  return {rotation_from_ypr({yaw, pitch, 0}), m.centre_in_cam};
}

ReregisterOptions step_policy() {
  ReregisterOptions o;
  o.policy = ReregisterPolicy::kViewChange;
  return o;
}

TEST(Reregisterer, ThetaCIsTheBaselineSeenFromTheHead) {
  const StereoRig rig = testing::converged_test_rig(false);
  Reregisterer rr(rig, {}, 61);
  rr.reset(testing::small_face_model());
  // 200 mm baseline seen from 750 mm: 2 atan(100 / 750) with the head in front of the right
  // camera is atan(200 / 750) = 14.9 deg.
  EXPECT_NEAR(rr.theta_c_deg(), std::atan(200.0 / 750) * 180 / CV_PI, 0.05);
}

TEST(Reregisterer, StepPolicyCapturesANewViewOnceItIsFarEnough) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  Reregisterer rr(rig, step_policy(), 61);
  rr.reset(m);
  const StereoFrame frame = gradient_frame(rig, 30);
  std::vector<int> grown;
  // 5 deg from the creation view: every cluster covers it.
  rr.update(frame, at(m, 5), at(m, 5), 0.9, &m, &grown);
  EXPECT_TRUE(grown.empty());
  // 25 deg: every visible feature gains exactly one texture this frame; feature 0 (azimuth
  // -40, hidden beyond -40 + 60 = 20 deg) none.
  const Pose p = at(m, 25);
  rr.update(frame, p, p, 0.9, &m, &grown);
  EXPECT_EQ(grown, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(m.features[0].cluster.size(), 2u);
  for (const Feature& f : m.features) {
    if (f.id == 0) continue;
    ASSERT_EQ(f.cluster.size(), 3u);
    const Texture& t = f.cluster.back();
    EXPECT_EQ(t.frame, 30);
    EXPECT_EQ(t.patch.rows, 61);
    EXPECT_EQ(t.right_from_model.R, p.R);
    // Cut centred exactly (sub-pixel) on the model projection in its camera.
    cv::Point2d px;
    ASSERT_TRUE(project(rig, t.camera, p.apply(f.position), &px));
    cv::Mat expected;
    cv::getRectSubPix(t.camera == Camera::kRight ? frame.right : frame.left, {61, 61},
                      cv::Point2f(px), expected);
    EXPECT_EQ(cv::norm(t.patch, expected, cv::NORM_INF), 0);
  }
}

TEST(Reregisterer, LowConfidenceFullClustersAndHiddenFeaturesGetNothing) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  ReregisterOptions o = step_policy();
  o.max_cluster = 3;
  Reregisterer rr(rig, o, 61);
  rr.reset(m);
  const StereoFrame frame = gradient_frame(rig, 1);
  std::vector<int> grown;
  rr.update(frame, at(m, 25), at(m, 25), 0.3, &m, &grown);
  EXPECT_TRUE(grown.empty());
  rr.update(frame, at(m, 25), at(m, 25), 0.9, &m, &grown);
  rr.update(frame, at(m, 45), at(m, 45), 0.9, &m, &grown);
  // The 45 deg frame: clusters are full (3); feature 0 (azimuth -40) is hidden at both poses.
  EXPECT_TRUE(grown.empty());
  for (const Feature& f : m.features) EXPECT_EQ(f.cluster.size(), f.id == 0 ? 2u : 3u);
}

TEST(Reregisterer, MixedViewCapturesWhereTheLeftCameraSeesTheRightCreationView) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  Reregisterer rr(rig, {}, 61);
  rr.reset(m);
  const double tc = rr.theta_c_deg();
  const StereoFrame frame = gradient_frame(rig, 12);
  std::vector<int> grown;
  bool moment = true;
  // Turning left, still approaching the mixed view (the next frame is closer to it), and
  // every view within theta_c of a texture: nothing.
  rr.update(frame, at(m, tc - 3), at(m, tc - 1.5), 0.9, &m, &grown, &moment);
  EXPECT_FALSE(moment);
  EXPECT_TRUE(grown.empty());
  // At theta_c, moving on: the left camera sees what the right creation textures show, the
  // minimum of eq. 5.9. The right camera's view (theta_c from its creation texture) is new.
  rr.update(frame, at(m, tc), at(m, tc + 1.5), 0.9, &m, &grown, &moment);
  EXPECT_TRUE(moment);
  EXPECT_EQ(grown.size(), 5u);  // every feature (azimuth -40 is visible up to yaw 20)
  for (int id : grown) EXPECT_EQ(m.find_feature(id)->cluster.back().camera, Camera::kRight);
  // The same view again: covered now, so nothing new.
  rr.update(frame, at(m, tc), at(m, tc + 1.5), 0.9, &m, &grown, &moment);
  EXPECT_TRUE(grown.empty());
}

// Pitch moves the views across the baseline, which no camera anticipates: nothing is
// captured at `below` (deg of pitch), the right view of every visible feature at `above`.
// Each is a fraction of theta_c plus an offset.
void expect_pitch_capture(const ReregisterOptions& o, double below_tc, double below_deg,
                          double above_tc, double above_deg) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  Reregisterer rr(rig, o, 61);
  rr.reset(m);
  const double tc = rr.theta_c_deg();
  const StereoFrame frame = gradient_frame(rig, 3);
  std::vector<int> grown;
  bool moment = true;
  const double below = below_tc * tc + below_deg, above = above_tc * tc + above_deg;
  rr.update(frame, at(m, 0, below), at(m, 0, below + 0.5), 0.9, &m, &grown, &moment);
  EXPECT_FALSE(moment);
  EXPECT_TRUE(grown.empty());
  rr.update(frame, at(m, 0, above), at(m, 0, above + 1), 0.9, &m, &grown, &moment);
  EXPECT_FALSE(moment);
  EXPECT_EQ(grown.size(), 5u);
}

// A texture serves +- theta_c / 2 across the baseline too.
TEST(Reregisterer, MixedViewCapturesPitchBeyondHalfThetaC) {
  expect_pitch_capture({}, 0.5, -1.5, 0.5, 2);
}

TEST(Reregisterer, WithoutTheAcrossBaselineRulePitchWaitsForAThetaCStep) {
  ReregisterOptions o;
  o.across_baseline_fraction = 0;
  expect_pitch_capture(o, 1, -2, 1, 4);
}

TEST(Reregisterer, NothingIsCapturedInATurnFasterThanTheCaptureSpeed) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = testing::small_face_model();
  ReregisterOptions o = step_policy();
  o.max_capture_speed_deg = 3;
  Reregisterer rr(rig, o, 61);
  rr.reset(m);
  const StereoFrame frame = gradient_frame(rig, 30);
  std::vector<int> grown;
  // 25 deg, turning 5 deg per frame: motion blur; nothing is cut.
  rr.update(frame, at(m, 25), at(m, 30), 0.9, &m, &grown);
  EXPECT_TRUE(grown.empty());
  // The same view, turning 2 deg per frame: captured.
  rr.update(frame, at(m, 25), at(m, 27), 0.9, &m, &grown);
  EXPECT_EQ(grown, (std::vector<int>{1, 2, 3, 4}));
}

TEST(Reregisterer, OptionsCheck) {
  EXPECT_TRUE(ReregisterOptions{}.Check().ok());
  ReregisterOptions o;
  o.mixed_view_tolerance = 1.5;
  EXPECT_NE(o.Check().message().find("mixed_view_tolerance"), std::string::npos);
  o = {};
  o.across_baseline_fraction = 1.5;
  EXPECT_NE(o.Check().message().find("across_baseline_fraction"), std::string::npos);
  o = {};
  o.max_capture_speed_deg = -1;
  EXPECT_NE(o.Check().message().find("max_capture_speed_deg"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
