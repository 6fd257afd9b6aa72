// Re-acquisition hypotheses: the last and creation poses first, then the model's keyframe
// views nearest to the last pose, apart from each other, cycled by lost-frame count.
#include "engine/track/reacquisition.h"

#include <gtest/gtest.h>

#include "engine/geometry/rotation.h"
#include "tests/engine/track/track_fixture.h"

namespace gazeflow {
namespace {

Pose yawed(double yaw, cv::Vec3d t = {0, 0, 750}) { return {rotation_from_ypr({yaw, 0, 0}), t}; }

FaceModel model_with_keyframes(std::initializer_list<double> yaws) {
  FaceModel m = testing::small_face_model();
  Keyframe k0;
  k0.right_from_model = m.initial_pose();
  m.add_keyframe(k0);
  for (double y : yaws) {
    Keyframe k;
    k.right_from_model = yawed(y);
    m.add_keyframe(k);
  }
  return m;
}

double yaw_of(const Pose& p) { return ypr_from_rotation(p.R).yaw_deg; }

TEST(Reacquisition, KeyframeViewsNearestTheLossComeAfterLastAndCreation) {
  const FaceModel m = model_with_keyframes({20, 40, 45, 60, 80, 88, -30});
  const Pose last = yawed(85, {5, 2, 760});
  const std::vector<Pose> h = reacquisition_hypotheses(m, last, {});
  ASSERT_GE(h.size(), 5u);
  EXPECT_NEAR(yaw_of(h[0]), 85, 1e-9);
  EXPECT_NEAR(yaw_of(h[1]), 0, 1e-9);
  EXPECT_EQ(h[1].t, m.initial_pose().t);
  // 88 is within 10 deg of the last pose: skipped; then 80? also within 10: skipped; 60 next.
  EXPECT_NEAR(yaw_of(h[2]), 60, 1e-9);
  EXPECT_EQ(h[2].t, last.t);  // a view of the model, where the head was
  EXPECT_NEAR(yaw_of(h[3]), 45, 1e-9);
  EXPECT_NEAR(yaw_of(h[4]), 20, 1e-9);  // 40 is within 10 of 45
  EXPECT_NEAR(yaw_of(h.back()), -30, 1e-9);
}

TEST(Reacquisition, ShortLossesAlternateLastAndCreationThenTheListIsCycled) {
  const FaceModel m = model_with_keyframes({30, 60});
  const Pose last = yawed(62);
  const ReacquisitionOptions o;
  EXPECT_NEAR(yaw_of(reacquisition_hypothesis(m, last, 1, true, o)), 0, 1e-9);
  EXPECT_NEAR(yaw_of(reacquisition_hypothesis(m, last, 2, true, o)), 62, 1e-9);
  const std::vector<Pose> h = reacquisition_hypotheses(m, last, o);
  ASSERT_EQ(h.size(), 3u);  // last, creation, 30 (60 is within 10 deg of the last pose)
  for (int lost = 3; lost < 12; ++lost)
    EXPECT_NEAR(yaw_of(reacquisition_hypothesis(m, last, lost, false, o)),
                yaw_of(h[(lost - 1) % 3]), 1e-9);
}

TEST(Reacquisition, HypothesesAreBounded) {
  const FaceModel m = model_with_keyframes({-80, -60, -40, -20, 20, 40, 60, 80});
  ReacquisitionOptions o;
  o.max_hypotheses = 4;
  EXPECT_EQ(reacquisition_hypotheses(m, yawed(5), o).size(), 4u);
  o.max_hypotheses = 1;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazeflow
