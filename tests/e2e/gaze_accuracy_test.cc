// Accuracy floors of the gaze chain (chapter 6) on simulator sessions: fixation zones, gaze
// direction, eye openness and blinks. Floors sit about 1.5x the error (or halfway from the
// measured score to 0) measured when they were set, given beside them.
#include "tests/e2e/e2e_session.h"

namespace gazeflow::e2e {
namespace {

// driving: glances at the road, mirrors, GPS, phone and tachograph with blinks (the first
// 15 s of the 30 s schedule).
TEST(GazeAccuracy, DrivingZonesGazeAndBlinks) {
  const E2eRun r = run_scenario("driving", 30, 450);
  EXPECT_EQ(r.stats.init_frame, 0);
  ASSERT_TRUE(r.report.zones.available);
  ASSERT_TRUE(r.report.gaze.available);
  EXPECT_GT(r.report.zones.accuracy, 0.90);          // measured 0.958 (lids following the eyes)
  EXPECT_LT(r.report.gaze.error_deg.median, 3.5);     // 2.58 deg
  ASSERT_TRUE(r.report.blinks.available);
  EXPECT_GE(r.report.blinks.recall, 0.8);             // 1.00 (5 blinks)
  EXPECT_GE(r.report.blinks.precision, 0.8);          // 1.00
  EXPECT_LT(r.report.eye_open.mean_abs_err, 0.17);    // 0.112
}

// night: very low light, headlight flashes, hands over the face, drowsy eyes (first 10 s).
TEST(GazeAccuracy, NightZones) {
  const E2eRun r = run_scenario("night", 30, 300);
  EXPECT_EQ(r.stats.init_frame, 0);
  ASSERT_TRUE(r.report.zones.available);
  EXPECT_GT(r.report.zones.accuracy, 0.90);          // measured 0.965
  EXPECT_LT(r.report.gaze.error_deg.median, 1.8);     // 1.21 deg
}

// driving with hooded eyes: heavy upper lids over the iris' top, lids that come down over the
// pupil on a look down (the first 10 s). Guards the iris fit (docs/gaze.md "The iris").
TEST(GazeAccuracy, HoodedEyesZones) {
  SimOptions so;
  so.scenario = "driving";
  so.seconds = 30;
  so.eyes = "hooded";
  const E2eRun r = run_frames(so, 0, 300);
  EXPECT_EQ(r.stats.init_frame, 0);
  ASSERT_TRUE(r.report.zones.available);
  EXPECT_GT(r.report.zones.accuracy, 0.90);          // measured 0.983
  EXPECT_LT(r.report.gaze.error_deg.median, 3.4);     // 2.31 deg
}

}  // namespace
}  // namespace gazeflow::e2e
