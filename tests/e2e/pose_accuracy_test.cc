// Accuracy floors of the pose pipeline on short simulator sessions. The floors are the
// thesis' Table 7.1 *with* bundle adjustment (yaw 0.98 / 1.54, pitch 1.81, roll 1.16),
// which the issue sets as the goal; measured values are well below them (docs/pipeline.md).
#include "tests/e2e/e2e_session.h"

namespace gazeflow::e2e {
namespace {

// yaw_sweep up to about 30 deg (the first 75 frames of the 12 s default schedule).
TEST(PoseAccuracy, YawSweepWithinThirtyDegrees) {
  const E2eRun r = run_scenario("yaw_sweep", 12, 75);
  EXPECT_EQ(r.stats.init_frame, 0);
  EXPECT_GE(r.report.success_rate, 0.99);
  EXPECT_LT(bin_error(r.report.yaw, "[0,15)"), 0.98);
  EXPECT_LT(bin_error(r.report.yaw, "[15,30)"), 1.54);
  EXPECT_LT(bin_error(r.report.pitch, "[0,15)"), 1.81);
  EXPECT_LT(r.report.geodesic_deg.mean, 1.5);
}

// pitch_roll up to about 17 deg of pitch (first 65 frames). Beyond ~15 deg of pitch the
// frontal textures stop matching without patch warping (§5.1.1, the next milestone).
TEST(PoseAccuracy, PitchUpToFifteenDegrees) {
  const E2eRun r = run_scenario("pitch_roll", 12, 65);
  EXPECT_EQ(r.stats.init_frame, 0);
  EXPECT_GE(r.report.success_rate, 0.99);
  EXPECT_LT(bin_error(r.report.pitch, "[0,15)"), 1.81);
  EXPECT_LT(bin_error(r.report.yaw, "[0,15)"), 0.98);
  EXPECT_LT(bin_error(r.report.roll, "[0,15)"), 1.16);
  EXPECT_LT(r.report.geodesic_deg.mean, 1.5);
}

}  // namespace
}  // namespace gazeflow::e2e
