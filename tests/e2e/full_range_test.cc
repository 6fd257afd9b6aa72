// Full-range floors (thesis Table 7.2; docs/pipeline.md "Measured"): the whole ±90 deg yaw sweep
// and the ±45 deg pitch schedule are tracked with the one model they started with, the wide bins
// stay near what they measured (about 1.5x, the measured value beside each floor) and the pose
// comes back to frontal without drift. Mixed-view re-registering, extension and BA all run as in
// `gazeflow run`.
#include "tests/e2e/e2e_session.h"

namespace gazeflow::e2e {
namespace {

TEST(FullRange, YawSweepToNinetyAndBackWithOneModel) {
  const E2eRun r = run_scenario("yaw_sweep", 12, 360);
  EXPECT_EQ(r.stats.init_frame, 0);
  EXPECT_EQ(r.stats.models_built, 1);
  EXPECT_EQ(r.stats.losses, 0);
  EXPECT_GE(r.stats.extensions, 1);
  EXPECT_GE(r.stats.ba.runs, 1);
  EXPECT_GE(r.report.success_rate, 0.99);
  EXPECT_LT(bin_error(r.report.yaw, "[30,45)"), 0.36);  // measured 0.24
  EXPECT_LT(bin_error(r.report.yaw, "[45,90]"), 1.44);  // 0.96
  ASSERT_GT(r.report.frontal_return.frames, 0);
  EXPECT_GT(r.report.frontal_return.excursion_deg, 80);
  EXPECT_LT(r.report.frontal_return.mean_err_deg, 0.27);  // 0.18 (14 frames)
}

// The model's bound (extension.max_features): set below what the sweep builds, the extension
// features most crowded by others leave it, and the sweep is still tracked to 90 deg and back.
TEST(FullRange, YawSweepWithinAModelBound) {
  TrackerOptions o;
  o.extension.max_features = 150;
  const E2eRun r = run_scenario("yaw_sweep", 12, 360, o);
  std::printf("features at most %d, at the end %d, evicted %d, extensions %d\n",
              r.max_model_features, r.stats.features, r.stats.evicted, r.stats.extensions);
  EXPECT_LE(r.max_model_features, o.extension.max_features);  // 204 unbounded
  EXPECT_GT(r.stats.evicted, 0);                               // 54
  EXPECT_EQ(r.stats.models_built, 1);
  EXPECT_EQ(r.stats.losses, 0);
  EXPECT_GE(r.report.success_rate, 0.99);
  EXPECT_LT(bin_error(r.report.yaw, "[45,90]"), 1.44);          // 0.95 (0.96 unbounded)
  EXPECT_LT(r.report.frontal_return.mean_err_deg, 0.36);       // 0.24 (0.18 unbounded)
}

TEST(FullRange, PitchToFortyFiveWithOneModel) {
  const E2eRun r = run_scenario("pitch_wide", 15, 450);
  EXPECT_EQ(r.stats.init_frame, 0);
  EXPECT_EQ(r.stats.models_built, 1);
  EXPECT_GE(r.report.success_rate, 0.99);
  EXPECT_LT(bin_error(r.report.pitch, "[15,30)"), 0.56);  // 0.37
  EXPECT_LT(bin_error(r.report.pitch, "[30,45)"), 0.65);  // 0.43
}

}  // namespace
}  // namespace gazeflow::e2e
