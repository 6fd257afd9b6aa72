// The small scoring helpers: percentiles, angle wrap, runs, recovery times, blink matching.
#include <gtest/gtest.h>

#include <cmath>

#include "host/eval/error_stats.h"
#include "host/eval/event_metrics.h"
#include "host/eval/rotation_metrics.h"

namespace gazeflow {
namespace {

TEST(ErrorStats, MeanMedianP95Max) {
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);  // 0..100, unsorted
  const auto s = summarize_errors(v);
  EXPECT_EQ(s.count, 101);
  EXPECT_DOUBLE_EQ(s.mean, 50);
  EXPECT_DOUBLE_EQ(s.median, 50);
  EXPECT_DOUBLE_EQ(s.p95, 95);
  EXPECT_DOUBLE_EQ(s.max, 100);
  const auto two = summarize_errors({1, 2});
  EXPECT_DOUBLE_EQ(two.median, 1.5);
  EXPECT_NEAR(two.p95, 1.95, 1e-12);
  const auto none = summarize_errors({});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

TEST(ErrorStats, AngleDifferenceWraps) {
  EXPECT_DOUBLE_EQ(angle_diff_deg(179, -179), -2);
  EXPECT_DOUBLE_EQ(angle_diff_deg(-179, 179), 2);
  EXPECT_DOUBLE_EQ(angle_diff_deg(10, 370), 0);
  EXPECT_DOUBLE_EQ(angle_diff_deg(0, 180), 180);
}

TEST(BinAccumulator, BinsByTrueAngleMagnitude) {
  BinAccumulator acc(thesis_yaw_bins());
  acc.add(-10, -9);  // [0,15): err 1
  acc.add(14.9, 11.9);  // [0,15): err 3
  acc.add(15, 20);   // [15,30): err 5
  acc.add(-90, -89);  // [45,90] is closed: err 1
  acc.add(91, 0);    // outside every bin
  const auto bins = acc.result();
  EXPECT_EQ(bins[0].frames, 2);
  EXPECT_DOUBLE_EQ(bins[0].mean_abs_err, 2);
  EXPECT_EQ(bins[1].frames, 1);
  EXPECT_DOUBLE_EQ(bins[1].mean_abs_err, 5);
  EXPECT_EQ(bins[2].frames, 0);
  EXPECT_TRUE(std::isnan(bins[2].mean_abs_err));
  EXPECT_EQ(bins[3].frames, 1);
  EXPECT_DOUBLE_EQ(bins[3].mean_abs_err, 1);
}

TEST(EventMetrics, Runs) {
  const auto runs = runs_of({true, true, false, true, false, false, true});
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].first, 0);
  EXPECT_EQ(runs[0].last, 1);
  EXPECT_EQ(runs[1].first, 3);
  EXPECT_EQ(runs[2].last, 6);
}

TEST(EventMetrics, RecoveryUsesTimestamps) {
  // Frame times are irregular on purpose: recovery is measured in seconds, not frames.
  const std::vector<double> t = {0, 0.1, 0.3, 0.6, 1.0, 1.5};
  const auto e = loss_and_recovery(t, {false, true, true, false, false, true});
  EXPECT_EQ(e.frames, 6);
  EXPECT_EQ(e.lost_frames, 3);
  EXPECT_EQ(e.events, 2);
  EXPECT_EQ(e.recovered, 1);
  EXPECT_NEAR(e.recover_mean_s, 0.5, 1e-12);
  EXPECT_NEAR(e.recover_max_s, 0.5, 1e-12);
}

TEST(EventMetrics, BlinkPrecisionRecall) {
  EvalOptions o;
  o.blink_match_tolerance_frames = 1;
  const double N = std::nan("");
  //            0    1    2    3    4    5    6    7    8    9   10   11   12   13
  std::vector<double> truth = {.9, .1, .1, .9, .9, .9, .9, .2, .9, .9, .9, .9, .0, .9};
  std::vector<double> est = {.9, .9, .9, .2, .9, .1, .9, .9, .9, .9, N, .9, .9, .9};
  // Truth blinks: [1,2], [7], [12]. Estimated: [3] (touches [1,2] within 1 frame), [5].
  const auto b = blink_scores(truth, est, o);
  EXPECT_EQ(b.truth_blinks, 3);
  EXPECT_EQ(b.estimated_blinks, 2);
  EXPECT_EQ(b.truth_detected, 1);
  EXPECT_EQ(b.estimated_matched, 1);
  EXPECT_DOUBLE_EQ(b.precision, 0.5);
  EXPECT_DOUBLE_EQ(b.recall, 1.0 / 3);
  o.blink_match_tolerance_frames = 0;
  const auto strict = blink_scores(truth, est, o);
  EXPECT_EQ(strict.truth_detected, 0);
  EXPECT_DOUBLE_EQ(strict.precision, 0.0);
}

}  // namespace
}  // namespace gazeflow
