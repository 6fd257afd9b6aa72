// The small scoring helpers: percentiles, angle wrap, runs, recovery times, blink matching,
// per-zone recall / precision and the gaze error split by vertical eye direction.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/gaze/zones.h"
#include "host/eval/error_stats.h"
#include "host/eval/event_metrics.h"
#include "host/eval/gaze_metrics.h"
#include "host/eval/rotation_metrics.h"
#include "host/eval/zone_metrics.h"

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

TEST(ZoneMetrics, RecallAndPrecisionFromConfusion) {
  ZoneEval z;
  z.labels = {"mirror_left", "phone", "road_center", kNoZone};
  // Rows truth, columns estimate. phone: 65 true frames, 25 right; every phone estimate is
  // right. road_center: 40 true, 30 right, also estimated on 4 mirror_left, 40 phone and 2
  // true no-zone frames. mirror_left: 5 true frames, below kMinRecallFrames.
  z.confusion = {{1, 0, 4, 0}, {0, 25, 40, 0}, {0, 0, 30, 10}, {0, 0, 2, 7}};
  zone_recall_precision(z.confusion, &z);
  ASSERT_EQ(z.per_zone.size(), 3u);  // kNoZone is not a zone
  EXPECT_EQ(z.per_zone.count(kNoZone), 0u);
  const ZoneRecall& phone = z.per_zone.at("phone");
  EXPECT_EQ(phone.frames, 65);
  EXPECT_EQ(phone.correct, 25);
  EXPECT_DOUBLE_EQ(phone.recall, 25.0 / 65);
  EXPECT_DOUBLE_EQ(phone.precision, 1.0);
  const ZoneRecall& road = z.per_zone.at("road_center");
  EXPECT_EQ(road.frames, 40);
  EXPECT_EQ(road.estimated, 76);  // the true no-zone frames count against it
  EXPECT_DOUBLE_EQ(road.recall, 0.75);
  EXPECT_DOUBLE_EQ(road.precision, 30.0 / 76);
  EXPECT_DOUBLE_EQ(z.per_zone.at("mirror_left").recall, 0.2);
  // mirror_left has the lowest recall but too few frames to rank.
  EXPECT_EQ(z.min_recall_zone, "phone");
  EXPECT_DOUBLE_EQ(z.min_recall, 25.0 / 65);
}

TEST(ZoneMetrics, RecallSkipsClosedEyesAndRareZones) {
  std::vector<std::string> truth, est;
  std::vector<bool> open;
  auto add = [&](int n, const std::string& t, const std::string& e, bool eyes_open) {
    for (int i = 0; i < n; ++i) truth.push_back(t), est.push_back(e), open.push_back(eyes_open);
  };
  add(12, "gps", "gps", true);
  add(8, "gps", "", false);  // eyes closed: in the confusion, not in the recall
  add(2, "phone", "gps", true);  // 9 eyes-open frames: too few to rank
  add(7, "phone", "phone", true);
  const ZoneEval z = zone_confusion(truth, est, open);
  EXPECT_EQ(z.confusion[0][2], 8);  // gps -> (none), eyes closed included
  EXPECT_EQ(z.per_zone.at("gps").frames, 12);
  EXPECT_DOUBLE_EQ(z.per_zone.at("gps").recall, 1.0);
  EXPECT_DOUBLE_EQ(z.per_zone.at("gps").precision, 12.0 / 14);
  EXPECT_EQ(z.per_zone.at("phone").frames, 9);
  EXPECT_DOUBLE_EQ(z.per_zone.at("phone").recall, 7.0 / 9);
  EXPECT_DOUBLE_EQ(z.per_zone.at("phone").precision, 1.0);
  EXPECT_EQ(z.min_recall_zone, "gps");  // phone's lower recall is not ranked
  EXPECT_DOUBLE_EQ(z.min_recall, 1.0);
  // No zone with kMinRecallFrames eyes-open frames: no minimum.
  const ZoneEval few = zone_confusion({"gps", "phone"}, {"gps", ""}, {true, true});
  EXPECT_TRUE(std::isnan(few.min_recall));
  EXPECT_EQ(few.min_recall_zone, "");
  EXPECT_TRUE(std::isnan(few.per_zone.at("phone").precision));  // never estimated
}

TEST(GazeMetrics, SplitByTrueEyePitch) {
  // Positive eye pitch looks down: eye_direction_in_head's y is +sin(pitch), camera y down.
  EXPECT_GT(eye_direction_in_head(0, 20)[1], 0);
  EXPECT_STREQ(gaze_vertical(8), "down");
  EXPECT_STREQ(gaze_vertical(7.9), "level");
  EXPECT_STREQ(gaze_vertical(-7.9), "level");
  EXPECT_STREQ(gaze_vertical(-8), "up");
  EXPECT_EQ(gaze_vertical(std::nan("")), nullptr);
  const GazeEval g = gaze_scores({{1, "eyes", 20}, {3, "eyes", 8}, {2, "head", 0},
                                  {4, "eyes", -3}, {6, "", -12}, {9, "eyes"}});
  EXPECT_EQ(g.error_deg.count, 6);
  ASSERT_EQ(g.by_vertical.size(), 3u);
  EXPECT_EQ(g.by_vertical.at("down").count, 2);
  EXPECT_DOUBLE_EQ(g.by_vertical.at("down").mean, 2);
  EXPECT_DOUBLE_EQ(g.by_vertical.at("down").p95, 2.9);
  EXPECT_EQ(g.by_vertical.at("level").count, 2);
  EXPECT_DOUBLE_EQ(g.by_vertical.at("level").median, 3);
  EXPECT_EQ(g.by_vertical.at("up").count, 1);  // no source needed
  EXPECT_DOUBLE_EQ(g.by_vertical.at("up").max, 6);
  EXPECT_EQ(g.by_source.at("eyes").count, 4);  // the NaN-pitch sample still counts there
  // With no samples the three splits are there, empty.
  const GazeEval none = gaze_scores({});
  EXPECT_EQ(none.by_vertical.at("up").count, 0);
  EXPECT_TRUE(std::isnan(none.by_vertical.at("down").mean));
}

}  // namespace
}  // namespace gazeflow
