// PosePredictor: constant velocity in rotation and translation, the 3x cap, reset.
#include "engine/track/pose_predictor.h"

#include <gtest/gtest.h>

#include "engine/geometry/rotation.h"

namespace gazeflow {
namespace {

Pose pose(double yaw, double x) { return {rotation_from_ypr({yaw, 0, 0}), {x, 0, 750}}; }

TEST(PosePredictor, OnePoseIsItsOwnPrediction) {
  PosePredictor p;
  p.reset(10, pose(5, 1));
  EXPECT_NEAR(ypr_from_rotation(p.predict(11).R).yaw_deg, 5, 1e-9);
  EXPECT_EQ(p.last_frame(), 10);
}

TEST(PosePredictor, ExtrapolatesTheLastMotion) {
  PosePredictor p;
  p.reset(0, pose(0, 0));
  p.add(1, pose(2, 1));
  const Pose next = p.predict(2);
  EXPECT_NEAR(ypr_from_rotation(next.R).yaw_deg, 4, 1e-9);
  EXPECT_NEAR(next.t[0], 2, 1e-12);
  // Two frames later: twice the motion; far later: capped at three times.
  EXPECT_NEAR(ypr_from_rotation(p.predict(3).R).yaw_deg, 6, 1e-9);
  EXPECT_NEAR(ypr_from_rotation(p.predict(20).R).yaw_deg, 8, 1e-9);
}

TEST(PosePredictor, KeepsOnlyTheLastTwoPosesAndResetForgets) {
  PosePredictor p;
  p.reset(0, pose(50, 0));
  p.add(1, pose(10, 0));
  p.add(2, pose(11, 0));  // the 50 deg pose no longer counts
  EXPECT_NEAR(ypr_from_rotation(p.predict(3).R).yaw_deg, 12, 1e-9);
  p.reset(7, pose(-3, 0));
  EXPECT_NEAR(ypr_from_rotation(p.predict(8).R).yaw_deg, -3, 1e-9);
}

}  // namespace
}  // namespace gazeflow
