// FeatureUsage: the pose's inliers are recorded per feature, and an over-full model gives up
// its demoted, then its most crowded extension features (of a close pair the less used) —
// never creation features, never the ones just added, exactly as many as it is over.
#include "engine/track/feature_usage.h"

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

// `n_creation` creation features, then extension features created at frames `created`.
FaceModel model_with(int n_creation, const std::vector<int>& created) {
  FaceModel m;
  for (int i = 0; i < n_creation; ++i) m.add_feature(Feature{});
  for (int frame : created) {
    Feature f;
    f.provenance = {FeatureOrigin::kExtension, frame, -1};
    m.add_feature(f);
  }
  return m;
}

// A frame in which `ids` were tracked in the right camera and `inlier` says which the pose kept.
void use(FeatureUsage& u, int frame, const std::vector<int>& ids, const std::vector<char>& inlier) {
  TrackedFeatures t;
  t.feature_ids[0] = ids;
  StereoPoseResult p;
  p.used_right = true;
  p.right.inlier_mask = inlier;
  u.record(frame, t, p);
}

const auto kNoneDemoted = [](int) { return false; };

TEST(FeatureUsage, RecordsInliersOnceAFrame) {
  FeatureUsage u;
  TrackedFeatures t;
  t.feature_ids[0] = {0, 1, 2};
  t.feature_ids[1] = {0, 2};
  StereoPoseResult p;
  p.used_right = p.used_left = true;
  p.right.inlier_mask = {1, 0, 1};
  p.left.inlier_mask = {1, 1};
  u.record(7, t, p);
  EXPECT_EQ(u.last_used(0), 7);
  EXPECT_EQ(u.frames_used(0), 1);  // both cameras, one frame
  EXPECT_EQ(u.last_used(1), -1);   // an outlier
  EXPECT_EQ(u.frames_used(2), 1);
  p.used_left = false;  // a camera the pose did not use counts for nothing
  p.right.inlier_mask = {0, 0, 0};
  u.record(8, t, p);
  EXPECT_EQ(u.last_used(2), 7);
  u.forget(0);
  EXPECT_EQ(u.last_used(0), -1);
  EXPECT_EQ(u.frames_used(0), 0);
  EXPECT_EQ(u.last_used(99), -1);
}

TEST(FeatureUsage, WithinTheBoundNothingLeaves) {
  const FaceModel m = model_with(3, {10, 20});
  FeatureUsage u;
  EXPECT_TRUE(u.over_budget(m, 5, kNoneDemoted, {}).empty());
  EXPECT_TRUE(u.over_budget(m, 50, kNoneDemoted, {}).empty());
}

TEST(FeatureUsage, LeastRecentlyUsedExtensionFeaturesLeaveFirst) {
  // ids 0-2 creation; 3, 4, 5, 6 extensions created at frames 10, 20, 30, 40.
  const FaceModel m = model_with(3, {10, 20, 30, 40});
  FeatureUsage u;
  use(u, 100, {0, 3, 5}, {1, 1, 1});  // 3 and 5 used lately; 4 last at its creation (20)
  use(u, 90, {6}, {1});
  // Over by 2: 4 (20), then 6 (90) — creation features 0-2 (never used) stay.
  EXPECT_EQ(u.over_budget(m, 5, kNoneDemoted, {}), (std::vector<int>{4, 6}));
  // The ones just added never leave, even if that leaves the model over its bound.
  const std::vector<int> keep{4, 6};
  EXPECT_EQ(u.over_budget(m, 5, kNoneDemoted, keep), (std::vector<int>{3, 5}));
  EXPECT_EQ(u.over_budget(m, 1, kNoneDemoted, keep), (std::vector<int>{3, 5}));
  // A demoted feature leaves before any used one, however recent.
  EXPECT_EQ(u.over_budget(m, 6, [](int id) { return id == 5; }, {}), (std::vector<int>{5}));
}

TEST(FeatureUsage, TiesGoToTheLeastUsedThenTheOldest) {
  const FaceModel m = model_with(0, {0, 0, 0, 0});
  FeatureUsage u;
  use(u, 5, {0, 1, 2, 3}, {1, 1, 1, 1});
  use(u, 6, {0, 1, 2, 3}, {1, 0, 1, 1});
  use(u, 7, {2, 3}, {1, 1});
  // Last used: 0 -> 6, 1 -> 5, 2 -> 7, 3 -> 7.
  EXPECT_EQ(u.over_budget(m, 3, kNoneDemoted, {}), (std::vector<int>{1}));
  EXPECT_EQ(u.over_budget(m, 2, kNoneDemoted, {}), (std::vector<int>{0, 1}));
  // 2 and 3 share frame 7 and three uses each: the older id leaves first.
  EXPECT_EQ(u.over_budget(m, 1, kNoneDemoted, {}), (std::vector<int>{0, 1, 2}));
  use(u, 8, {3}, {0});
  use(u, 8, {2}, {1});  // 2 is now the more recent
  EXPECT_EQ(u.over_budget(m, 1, kNoneDemoted, {}), (std::vector<int>{0, 1, 3}));
}

TEST(FeatureUsage, CrowdedFeaturesLeaveBeforeIsolatedOnes) {
  // Creation 0 at the origin; extensions 1 (2 mm from 0), 2 and 3 (5 mm apart, far from 0),
  // 4 alone on the other side of the head and never used since its creation.
  FaceModel m = model_with(1, {10, 10, 10, 10});
  m.features[1].position = {2, 0, 0};
  m.features[2].position = {0, 60, 0};
  m.features[3].position = {0, 65, 0};
  m.features[4].position = {0, 0, -120};
  FeatureUsage u;
  use(u, 100, {1, 2}, {1, 1});
  use(u, 50, {3}, {1});
  // 1 duplicates the creation feature, however recently it was used.
  EXPECT_EQ(u.over_budget(m, 4, kNoneDemoted, {}), (std::vector<int>{1}));
  // Then 2 and 3 are the closest pair: 3, used less recently, leaves; 4 stays.
  EXPECT_EQ(u.over_budget(m, 3, kNoneDemoted, {}), (std::vector<int>{1, 3}));
  // With 1 kept, the pair 2-3 goes first; then 2, now 60 mm from 0, before 4 (120 mm).
  const std::vector<int> keep{1};
  EXPECT_EQ(u.over_budget(m, 4, kNoneDemoted, keep), (std::vector<int>{3}));
  EXPECT_EQ(u.over_budget(m, 3, kNoneDemoted, keep), (std::vector<int>{2, 3}));
  // A demoted feature still leaves first, however isolated.
  EXPECT_EQ(u.over_budget(m, 4, [](int id) { return id == 4; }, {}), (std::vector<int>{4}));
}

}  // namespace
}  // namespace gazeflow
