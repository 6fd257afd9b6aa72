// FeatureHealth: a feature whose tracked position keeps an offset against the pose is demoted
// (stricter in deformable regions), noise alone demotes nobody, a recovered feature is
// reinstated, and a long demotion asks for a drop.
#include "engine/track/feature_health.h"

#include <random>

#include <gtest/gtest.h>

#include "engine/geometry/projection.h"
#include "tests/engine/track/track_fixture.h"

namespace gazeflow {
namespace {

// One frame of tracking at the creation pose: every feature at its projection plus noise,
// plus `offset` (px) for the features in `moved`.
TrackedFeatures frame(const StereoRig& rig, const FaceModel& m, std::mt19937& rng,
                      const std::vector<int>& moved, double offset) {
  std::normal_distribution<double> noise(0, 0.3);
  TrackedFeatures t;
  for (int c = 0; c < 2; ++c)
    for (const Feature& f : m.features) {
      cv::Point2d px;
      EXPECT_TRUE(project(rig, static_cast<Camera>(c), m.initial_pose().apply(f.position), &px));
      px += cv::Point2d(noise(rng), noise(rng));
      if (std::count(moved.begin(), moved.end(), f.id)) px.y += offset;
      t.feature_ids[c].push_back(f.id);
      t.pixels[c].push_back(px);
    }
  return t;
}

FaceModel many_features() {
  FaceModel m = testing::small_face_model();
  for (int i = 0; i < 15; ++i) {
    Feature f = m.features[i % 5];
    f.position[1] += 8 * (i + 1);
    m.add_feature(f);
  }
  return m;
}

TEST(FeatureHealth, APersistentOffsetDemotesNoiseDoesNot) {
  const StereoRig rig = testing::converged_test_rig(false);
  const FaceModel m = many_features();
  FeatureHealth h(rig, {});
  std::mt19937 rng(3);
  for (int k = 0; k < 30; ++k) h.update(m, frame(rig, m, rng, {4}, 4.0), m.initial_pose());
  EXPECT_TRUE(h.demoted(4));
  EXPECT_EQ(h.demoted_count(), 1);
  for (const Feature& f : m.features)
    if (f.id != 4) EXPECT_FALSE(h.demoted(f.id)) << f.id;
}

TEST(FeatureHealth, NoVerdictOnAFewFramesAndDeformableRegionsAreStricter) {
  const StereoRig rig = testing::converged_test_rig(false);
  FaceModel m = many_features();
  m.find_feature(7)->region = FeatureRegion::kDeformable;
  FeatureHealth h(rig, {});
  std::mt19937 rng(4);
  // A 1.2 px offset (about 3.4x the median residual of 0.35 px): too little for a rigid
  // feature (5x), enough for a deformable one (2x) — but not before min_frames.
  for (int k = 0; k < 5; ++k) h.update(m, frame(rig, m, rng, {6, 7}, 1.2), m.initial_pose());
  EXPECT_FALSE(h.demoted(7));
  for (int k = 0; k < 40; ++k) h.update(m, frame(rig, m, rng, {6, 7}, 1.2), m.initial_pose());
  EXPECT_FALSE(h.demoted(6));
  EXPECT_TRUE(h.demoted(7));
}

TEST(FeatureHealth, RecoveredFeaturesAreReinstatedAndLongDemotionsDropped) {
  const StereoRig rig = testing::converged_test_rig(false);
  const FaceModel m = many_features();
  FeatureHealthOptions o;
  o.drop_after_frames = 20;
  FeatureHealth h(rig, o);
  std::mt19937 rng(5);
  for (int k = 0; k < 25; ++k) h.update(m, frame(rig, m, rng, {2, 9}, 5.0), m.initial_pose());
  EXPECT_TRUE(h.demoted(2));
  EXPECT_TRUE(h.to_drop().empty());  // demoted for fewer than 20 tracked frames yet
  // Feature 2 comes back in line, feature 9 does not.
  for (int k = 0; k < 60; ++k) h.update(m, frame(rig, m, rng, {9}, 5.0), m.initial_pose());
  EXPECT_FALSE(h.demoted(2));
  EXPECT_EQ(h.to_drop(), std::vector<int>{9});
  h.forget(9);
  EXPECT_FALSE(h.demoted(9));
}

TEST(FeatureHealth, OptionsCheck) {
  EXPECT_TRUE(FeatureHealthOptions{}.Check().ok());
  FeatureHealthOptions o;
  o.reinstate_fraction = 1.5;
  EXPECT_NE(o.Check().message().find("reinstate_fraction"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
