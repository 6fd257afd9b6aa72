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
  EXPECT_GT(r.report.zones.accuracy, 0.80);          // measured 0.891
  EXPECT_LT(r.report.gaze.error_deg.median, 1.8);     // 1.22 deg
  ASSERT_TRUE(r.report.blinks.available);
  EXPECT_GE(r.report.blinks.recall, 0.8);             // 1.00 (5 blinks)
  EXPECT_LT(r.report.eye_open.mean_abs_err, 0.24);    // 0.158
}

// night: very low light, headlight flashes, hands over the face, drowsy eyes (first 10 s).
TEST(GazeAccuracy, NightZones) {
  const E2eRun r = run_scenario("night", 30, 300);
  EXPECT_EQ(r.stats.init_frame, 0);
  ASSERT_TRUE(r.report.zones.available);
  EXPECT_GT(r.report.zones.accuracy, 0.85);          // measured 0.931
  EXPECT_LT(r.report.gaze.error_deg.median, 1.7);     // 1.12 deg
}

}  // namespace
}  // namespace gazeflow::e2e
