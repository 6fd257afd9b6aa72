// Face model bookkeeping: azimuth sign, ±60° occlusion limits (§4.2.1), ids, keyframes.
#include "engine/model/face_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gazeflow {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A model-frame point at azimuth a (from V0 = -z) on a radius-80 mm circle.
cv::Vec3d at_azimuth(double a_deg, double y = 0) {
  return {80 * std::sin(a_deg * kDeg), y, -80 * std::cos(a_deg * kDeg)};
}

Feature feature_at(const FaceModel& m, double a_deg) {
  Feature f;
  f.position = at_azimuth(a_deg);
  f.azimuth_deg = m.azimuth_deg(f.position);
  f.limits = m.occlusion_limits(f.position);
  return f;
}

TEST(FaceModel, AzimuthFollowsYaw) {
  FaceModel m;  // V0 = (0, 0, -1)
  EXPECT_NEAR(m.azimuth_deg(at_azimuth(0, 40)), 0, 1e-9);
  EXPECT_NEAR(m.azimuth_deg(at_azimuth(35)), 35, 1e-9);
  EXPECT_NEAR(m.azimuth_deg(at_azimuth(-70)), -70, 1e-9);
  EXPECT_GT(m.azimuth_deg({50, 0, -60}), 0);  // image-right side (x > 0) is positive
  // After a head yaw equal to its azimuth, the point faces along V0 (azimuth 0).
  for (double a : {-50.0, 20.0, 65.0}) {
    const cv::Vec3d rotated = rotation_from_ypr({a, 0, 0}) * at_azimuth(a);
    EXPECT_NEAR(m.azimuth_deg(rotated), 0, 1e-9) << a;
  }
}

TEST(FaceModel, AzimuthIsMeasuredFromV0) {
  FaceModel m;
  m.view_vector = cv::Vec3d(std::sin(-10 * kDeg), 0, -std::cos(10 * kDeg));  // V0 at -10 deg
  EXPECT_NEAR(m.azimuth_deg(at_azimuth(-10)), 0, 1e-9);
  EXPECT_NEAR(m.azimuth_deg(at_azimuth(25)), 35, 1e-9);
}

TEST(FaceModel, VisibilityFlipsAtPlusMinusSixtyDegrees) {
  FaceModel m;
  const Feature front = feature_at(m, 0);
  EXPECT_TRUE(front.visible({0, 0, 0}));
  EXPECT_TRUE(front.visible({59.9, 0, 0}));
  EXPECT_FALSE(front.visible({60.1, 0, 0}));
  EXPECT_TRUE(front.visible({-59.9, 0, 0}));
  EXPECT_FALSE(front.visible({-60.1, 0, 0}));
  // Pitch and roll do not hide points on a vertical cylinder.
  EXPECT_TRUE(front.visible({10, 40, -30}));

  const Feature cheek = feature_at(m, 30);  // limits [-30, 90]
  EXPECT_NEAR(cheek.limits.min_yaw_deg, -30, 1e-9);
  EXPECT_NEAR(cheek.limits.max_yaw_deg, 90, 1e-9);
  EXPECT_TRUE(cheek.visible({89.9, 0, 0}));
  EXPECT_FALSE(cheek.visible({-30.1, 0, 0}));

  m.occlusion_half_range_deg = 45;
  const Feature narrow = feature_at(m, 0);
  EXPECT_TRUE(narrow.visible({44.9, 0, 0}));
  EXPECT_FALSE(narrow.visible({45.1, 0, 0}));
}

TEST(FaceModel, IdsAreStableAndVisibleFeaturesAreListed) {
  FaceModel m;
  const int a = m.add_feature(feature_at(m, -40));
  const int b = m.add_feature(feature_at(m, 0));
  const int c = m.add_feature(feature_at(m, 40));
  EXPECT_EQ(a, 0);
  EXPECT_EQ(b, 1);
  EXPECT_EQ(c, 2);
  m.features.erase(m.features.begin() + 1);  // e.g. dropped by bundle adjustment
  const int d = m.add_feature(feature_at(m, 10));
  EXPECT_EQ(d, 3);
  ASSERT_NE(m.find_feature(c), nullptr);
  EXPECT_NEAR(m.find_feature(c)->azimuth_deg, 40, 1e-9);
  EXPECT_EQ(m.find_feature(b), nullptr);
  EXPECT_EQ(m.find_feature(99), nullptr);
  EXPECT_EQ(m.visible_features({0, 0, 0}), (std::vector<int>{a, c, d}));
  EXPECT_EQ(m.visible_features({85, 0, 0}), (std::vector<int>{c}));   // 40 + 60 > 85
  EXPECT_EQ(m.visible_features({-65, 0, 0}), (std::vector<int>{a}));
  const Pose turned{rotation_from_ypr({85, 5, -3}), {0, 0, 800}};
  EXPECT_EQ(m.visible_features(turned), (std::vector<int>{c}));  // 10 - 60 > -65
}

TEST(FaceModel, KeyframesAndInitialPose) {
  FaceModel m;
  m.centre_in_cam = {-20, 15, 800};
  const Pose p = m.initial_pose();
  EXPECT_LT(cv::norm(p.apply(cv::Vec3d(0, 0, 0)) - m.centre_in_cam), 1e-12);
  Keyframe k;
  k.frame = 12;
  k.right_from_model = p;
  k.observations.push_back({0, Camera::kLeft, {100, 200}});
  EXPECT_EQ(m.add_keyframe(k), 0);
  EXPECT_EQ(m.add_keyframe(k), 1);
  EXPECT_EQ(m.keyframes.back().frame, 12);
  EXPECT_EQ(m.keyframes.back().observations.size(), 1u);
  EXPECT_TRUE(m.landmarks.empty());
}

TEST(FaceModel, RemovingAFeatureTakesItsObservationsAndEmptiedKeyframes) {
  FaceModel m;
  const int a = m.add_feature(feature_at(m, 0)), b = m.add_feature(feature_at(m, 30)),
            c = m.add_feature(feature_at(m, 50));
  Keyframe k0, k1, k2;
  k0.observations = {{a, Camera::kRight, {1, 1}}, {b, Camera::kRight, {2, 2}}};  // creation
  k1.observations = {{b, Camera::kRight, {3, 3}}, {b, Camera::kLeft, {4, 4}}};
  k2.observations = {{b, Camera::kLeft, {5, 5}}, {c, Camera::kLeft, {6, 6}}};
  m.add_keyframe(k0);
  const int id1 = m.add_keyframe(k1), id2 = m.add_keyframe(k2);
  EXPECT_TRUE(m.remove_feature(b));
  EXPECT_FALSE(m.remove_feature(b));
  EXPECT_EQ(m.find_feature(b), nullptr);
  ASSERT_NE(m.find_feature(c), nullptr);  // the lookup still works after an erase
  ASSERT_EQ(m.keyframes.size(), 2u);      // k1 had only b
  EXPECT_EQ(m.keyframes[0].observations.size(), 1u);
  EXPECT_EQ(m.keyframes[1].id, id2);
  ASSERT_EQ(m.keyframes[1].observations.size(), 1u);
  EXPECT_EQ(m.keyframes[1].observations[0].feature_id, c);
  // The creation keyframe stays even when emptied: it fixes BA's gauge (§5.4.2).
  EXPECT_TRUE(m.remove_feature(a));
  EXPECT_TRUE(m.remove_feature(c));
  ASSERT_EQ(m.keyframes.size(), 1u);
  EXPECT_EQ(m.keyframes[0].id, 0);
  EXPECT_FALSE(m.remove_keyframe(0));
  EXPECT_FALSE(m.remove_keyframe(id1));
  EXPECT_EQ(m.add_feature(feature_at(m, 10)), c + 1);  // ids are never reused
}

}  // namespace
}  // namespace gazeflow
