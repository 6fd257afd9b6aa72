// collect_tracked_features: the best texture per feature and camera (eq. 5.7), every size
// above h_tc (eq. 4.9), observations in model order.
#include "engine/track/tracked_features.h"

#include <gtest/gtest.h>

#include "tests/engine/track/track_fixture.h"

namespace gazeflow {
namespace {

NccResult result(float score, float smallest, cv::Point2f at) {
  NccResult r;
  r.valid = true;
  r.n_sizes = 3;
  r.size_scores = {smallest, score / 3, score / 3, 0};
  r.score = score;
  r.subpixel = at;
  return r;
}

TEST(TrackedFeatures, BestTextureWinsAndEverySizeMustClearTheThreshold) {
  const StereoRig rig = testing::converged_test_rig(false);
  const FaceModel m = testing::small_face_model();
  const std::vector<TrackSlot> slots{{3, Camera::kRight, 0}, {3, Camera::kRight, 1},
                                     {1, Camera::kLeft, 0},  {1, Camera::kRight, 0},
                                     {2, Camera::kRight, 0}};
  const std::vector<NccResult> results{
      result(2.4, 0.8, {100, 200}), result(2.7, 0.9, {101, 201}),  // feature 3: texture 1 wins
      result(2.5, 0.75, {300, 310}),                               // feature 1 left: kept
      result(2.9, 0.65, {400, 410}),                               // smallest size < 0.7
      result(2.2, 0.71, {500, 510})};
  const TrackedFeatures t = collect_tracked_features(rig, m, slots, results, 0.7f);
  EXPECT_EQ(t.feature_ids[0], (std::vector<int>{2, 3}));  // model order, not job order
  EXPECT_EQ(t.pixels[0][1], cv::Point2d(101, 201));
  EXPECT_FLOAT_EQ(t.scores[0][1], 2.7f);
  EXPECT_EQ(t.feature_ids[1], (std::vector<int>{1}));
  EXPECT_EQ(t.n_features, 3);
  ASSERT_EQ(t.camera[0].model_points.size(), 2u);
  EXPECT_EQ(t.camera[0].model_points[1],
            cv::Point3d(m.features[3].position[0], m.features[3].position[1],
                        m.features[3].position[2]));
  EXPECT_EQ(t.camera[0].normalized_points.size(), 2u);
  EXPECT_GT(t.camera[1].focal_px, 1000);
}

TEST(TrackedFeatures, InvalidResultsAndUnknownFeaturesAreIgnored) {
  const StereoRig rig = testing::converged_test_rig(false);
  const FaceModel m = testing::small_face_model();
  NccResult invalid = result(2.9, 0.95, {1, 1});
  invalid.valid = false;
  const std::vector<TrackSlot> slots{{0, Camera::kRight, 0}, {99, Camera::kRight, 0}};
  const std::vector<NccResult> results{invalid, result(2.9, 0.95, {1, 1})};
  const TrackedFeatures t = collect_tracked_features(rig, m, slots, results, 0.7f);
  EXPECT_EQ(t.n_features, 0);
  EXPECT_TRUE(t.camera[0].model_points.empty());
}

}  // namespace
}  // namespace gazeflow
