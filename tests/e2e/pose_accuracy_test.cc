// Accuracy floors of the pose pipeline on short simulator sessions. Each floor sits about
// 1.5x above the value measured when it was set (given beside it), so a regression shows
// long before the thesis' Table 7.1 values (yaw 0.98 / 1.54, pitch 1.81, roll 1.16) would.
#include "tests/e2e/e2e_session.h"

namespace gazeflow::e2e {
namespace {

// yaw_sweep up to about 30 deg (the first 75 frames of the 12 s default schedule).
TEST(PoseAccuracy, YawSweepWithinThirtyDegrees) {
  const E2eRun r = run_scenario("yaw_sweep", 12, 75);
  EXPECT_EQ(r.stats.init_frame, 0);
  EXPECT_GE(r.report.success_rate, 0.99);
  EXPECT_LT(bin_error(r.report.yaw, "[0,15)"), 0.39);    // measured 0.26
  EXPECT_LT(bin_error(r.report.yaw, "[15,30)"), 0.79);   // 0.53
  EXPECT_LT(bin_error(r.report.pitch, "[0,15)"), 0.08);  // 0.05
  EXPECT_LT(r.report.geodesic_deg.mean, 0.47);           // 0.31
}

// pitch_roll up to about 17 deg of pitch (first 65 frames).
TEST(PoseAccuracy, PitchUpToFifteenDegrees) {
  const E2eRun r = run_scenario("pitch_roll", 12, 65);
  EXPECT_EQ(r.stats.init_frame, 0);
  EXPECT_GE(r.report.success_rate, 0.99);
  EXPECT_LT(bin_error(r.report.pitch, "[0,15)"), 0.20);  // measured 0.13
  EXPECT_LT(bin_error(r.report.yaw, "[0,15)"), 0.15);    // 0.10
  EXPECT_LT(bin_error(r.report.roll, "[0,15)"), 0.05);   // 0.03
  EXPECT_LT(r.report.geodesic_deg.mean, 0.29);           // 0.19
}

}  // namespace
}  // namespace gazeflow::e2e
