// The tracker's state machine: every transition and the counters summary.json reports.
#include "engine/pipeline/tracking_state.h"

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

TEST(TrackingState, InitialisesThenTracks) {
  TrackingStateMachine m({});
  EXPECT_EQ(m.state(), TrackerState::kInitialising);
  EXPECT_TRUE(m.wants_model());
  EXPECT_FALSE(m.has_model());
  m.pose_missed();  // no model: nothing to lose
  EXPECT_EQ(m.state(), TrackerState::kInitialising);
  EXPECT_EQ(m.counters().losses, 0);
  m.model_built(12);
  EXPECT_EQ(m.state(), TrackerState::kTracking);
  EXPECT_FALSE(m.wants_model());
  EXPECT_EQ(m.counters().init_frame, 12);
  EXPECT_EQ(m.counters().models_built, 1);
}

TEST(TrackingState, ShortLossIsLostThenReacquiring) {
  TrackingStateOptions o;
  o.reacquire_after = 2;
  o.rebuild_after = 5;
  TrackingStateMachine m(o);
  m.model_built(0);
  m.pose_missed();
  EXPECT_EQ(m.state(), TrackerState::kLost);
  EXPECT_EQ(m.counters().losses, 1);
  m.pose_missed();
  EXPECT_EQ(m.state(), TrackerState::kLost);
  m.pose_missed();
  EXPECT_EQ(m.state(), TrackerState::kReacquiring);
  EXPECT_EQ(m.lost_frames(), 3);
  EXPECT_EQ(m.counters().losses, 1);  // one loss event, however long
  m.pose_found();
  EXPECT_EQ(m.state(), TrackerState::kTracking);
  EXPECT_EQ(m.counters().reacquired, 1);
  EXPECT_EQ(m.lost_frames(), 0);
  m.pose_missed();
  m.pose_found();  // recovered from plain 'lost' too
  EXPECT_EQ(m.counters().reacquired, 2);
  EXPECT_EQ(m.counters().losses, 2);
}

TEST(TrackingState, ANewModelOnlyAfterALongReacquisition) {
  TrackingStateOptions o;
  o.reacquire_after = 2;
  o.rebuild_after = 5;
  TrackingStateMachine m(o);
  m.model_built(0);
  for (int i = 0; i < 5; ++i) {
    m.pose_missed();
    EXPECT_FALSE(m.wants_model()) << i;
  }
  m.pose_missed();
  EXPECT_TRUE(m.wants_model());
  EXPECT_TRUE(m.has_model());  // the old model is still searched for meanwhile
  m.model_built(40);
  EXPECT_EQ(m.state(), TrackerState::kTracking);
  EXPECT_EQ(m.counters().models_built, 2);
  EXPECT_EQ(m.counters().init_frame, 0);  // the first model's frame
  EXPECT_EQ(m.counters().reacquired, 0);
}

TEST(TrackingState, OptionsCheck) {
  EXPECT_TRUE(TrackingStateOptions{}.Check().ok());
  TrackingStateOptions o;
  o.rebuild_after = 0;
  EXPECT_NE(o.Check().message().find("rebuild_after"), std::string::npos);
}

}  // namespace
}  // namespace gazeflow
