// Detector-seeded hypotheses: the face point from two boxes, the views in turn, the pose that
// puts the face point back where the detections saw it.
#include "engine/pipeline/detection_hypothesis.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"
#include "tests/engine/test_rig.h"

namespace gazeflow {
namespace {

// Boxes of `side` px centred on the projections of X.
FaceBoxes boxes_around(const StereoRig& rig, const cv::Vec3d& X, int side) {
  FaceBoxes b;
  for (Camera cam : {Camera::kRight, Camera::kLeft}) {
    cv::Point2d px;
    EXPECT_TRUE(project(rig, cam, X, &px));
    const cv::Rect r(cvRound(px.x - side / 2.0), cvRound(px.y - side / 2.0), side, side);
    (cam == Camera::kRight ? b.right_detected : b.left_detected) = r;
  }
  b.right = b.right_detected;
  b.left = b.left_detected;
  return b;
}

TEST(DetectionHypothesis, TriangulatesTheBoxCentres) {
  const StereoRig rig = testing::converged_test_rig(false);
  const cv::Vec3d X(-30, 20, 720);
  const std::optional<cv::Vec3d> p = detected_face_point(rig, boxes_around(rig, X, 200));
  ASSERT_TRUE(p.has_value());
  // Whole-pixel boxes: within a few mm of the point (depth from a ~1 px disparity error).
  EXPECT_LT(cv::norm(*p - X), 5.0);
}

TEST(DetectionHypothesis, PutsTheFacePointWhereItWasDetected) {
  FaceModel m;
  m.centre_in_cam = cv::Vec3d(10, -5, 760);
  EXPECT_FALSE(detection_hypothesis(m, cv::Matx33d::eye(), {0, 0, 700}).has_value());  // NaN
  m.detected_face_offset = cv::Vec3d(0, 15, -80);  // the face point lies in front of the axis
  const cv::Matx33d R = rotation_from_ypr({30, -10, 5});
  const cv::Vec3d p(-40, 30, 650);
  const std::optional<Pose> h = detection_hypothesis(m, R, p);
  ASSERT_TRUE(h.has_value());
  EXPECT_LT(rotation_angle_deg(h->R, R), 1e-9);
  EXPECT_LT(cv::norm(h->apply(m.detected_face_offset) - p), 1e-9);
  // At the creation pose the creation face point comes back.
  const std::optional<Pose> h0 =
      detection_hypothesis(m, cv::Matx33d::eye(), m.centre_in_cam + m.detected_face_offset);
  EXPECT_LT(cv::norm(h0->t - m.centre_in_cam), 1e-9);
}

TEST(DetectionHypothesis, CreationOrientationFirstThenSeparatedKeyframeViews) {
  FaceModel m;
  for (double yaw : {3.0, 40.0, 12.0, 45.0, -25.0}) {
    Keyframe k;
    k.right_from_model.R = rotation_from_ypr({yaw, 0, 0});
    m.keyframes.push_back(k);
  }
  ReacquisitionOptions o;
  o.max_hypotheses = 4;
  o.min_separation_deg = 10;
  const std::vector<cv::Matx33d> v = detection_rotations(m, o);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_LT(rotation_angle_deg(v[0], cv::Matx33d::eye()), 1e-12);
  // 3 deg is too near the creation view; then by distance from it: 12, -25, 40 (45 is within
  // 10 deg of 40, and the list is full anyway).
  EXPECT_NEAR(ypr_from_rotation(v[1]).yaw_deg, 12, 1e-9);
  EXPECT_NEAR(ypr_from_rotation(v[2]).yaw_deg, -25, 1e-9);
  EXPECT_NEAR(ypr_from_rotation(v[3]).yaw_deg, 40, 1e-9);
}

}  // namespace
}  // namespace gazeflow
