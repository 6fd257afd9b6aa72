// Eye closures (blink per run, eyes_closed from 1 s with its onset at the crossing frame)
// and PRC: overall, the sliding window with its prc_high / prc_low intervals, judged only
// over a full window with enough valid frames.
#include <gtest/gtest.h>

#include "tests/engine/analytics/sequence.h"

namespace gazeflow {
namespace {

using testing::MonitorRun;
using testing::Reported;
using testing::ZoneSequence;
using testing::run_monitor;

constexpr double kClosed = 0.1;

TEST(Blinks, EveryClosedRunIsABlinkAndALongOneAlsoEyesClosed) {
  ZoneSequence seq(30);
  seq.zone("road_center", 30).zone("road_center", 5, kClosed).zone("road_center", 30);
  seq.zone("road_center", 36, kClosed).zone("road_center", 30);
  const MonitorRun run = run_monitor(seq);
  const std::vector<Reported> blinks = run.completed_of(event_kind::kBlink);
  ASSERT_EQ(blinks.size(), 2u);
  EXPECT_EQ(blinks[0].event.start_frame, 30);
  EXPECT_EQ(blinks[0].event.end_frame, 34);
  EXPECT_NEAR(blinks[0].event.value, 5 / 30.0, 1e-9);
  EXPECT_EQ(blinks[0].at_frame, 35);
  EXPECT_EQ(blinks[1].event.start_frame, 65);
  EXPECT_EQ(blinks[1].event.end_frame, 100);
  EXPECT_NEAR(blinks[1].event.value, 1.2, 1e-9);

  const std::vector<Reported> closed = run.completed_of(event_kind::kEyesClosed);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].event.start_frame, 65);
  EXPECT_EQ(closed[0].event.end_frame, 100);
  EXPECT_NEAR(closed[0].event.end_s, 101 / 30.0, 1e-9);
  EXPECT_NEAR(closed[0].event.value, 1.2, 1e-9);
  EXPECT_EQ(closed[0].at_frame, 101);
  const std::vector<Reported> on = run.onsets_of(event_kind::kEyesClosed);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].at_frame, 94);  // the 30th closed frame: 1.0 s
  EXPECT_EQ(on[0].event.end_frame, -1);
  EXPECT_NEAR(on[0].event.value, 1.0, 1e-9);

  EXPECT_EQ(run.stats.blinks, 2);
  EXPECT_NEAR(run.stats.closed_s, 41 / 30.0, 1e-9);
  EXPECT_NEAR(run.stats.blink_rate_per_min, 2 / (131 / 30.0 / 60), 1e-9);
  EXPECT_EQ(run.stats.event_counts.at(event_kind::kBlink), 2);
  EXPECT_EQ(run.stats.event_counts.at(event_kind::kEyesClosed), 1);
}

TEST(Blinks, JustUnderOneSecondIsOnlyABlink) {
  ZoneSequence seq(30);
  seq.zone("road_center", 10).zone("road_center", 29, kClosed).zone("road_center", 10);
  const MonitorRun run = run_monitor(seq);
  EXPECT_EQ(run.completed_of(event_kind::kBlink).size(), 1u);
  EXPECT_TRUE(run.completed_of(event_kind::kEyesClosed).empty());
  EXPECT_TRUE(run.onsets_of(event_kind::kEyesClosed).empty());
}

TEST(Blinks, UnknownOpennessEndsARunAndAnOpenRunClosesAtFinish) {
  ZoneSequence seq(10);
  seq.zone("road_center", 3, kClosed).zone("road_center", 1, NAN).zone("road_center", 3, kClosed);
  const MonitorRun run = run_monitor(seq);
  const std::vector<Reported> blinks = run.completed_of(event_kind::kBlink);
  ASSERT_EQ(blinks.size(), 2u);
  EXPECT_EQ(blinks[0].event.end_frame, 2);
  EXPECT_EQ(blinks[1].event.start_frame, 4);
  EXPECT_EQ(blinks[1].event.end_frame, 6);
  EXPECT_EQ(blinks[1].at_frame, -1);
}

// 10 fps, a 10 s window: 10 s road centre, 10 s radio, 10 s road centre. The window ending
// at frame f holds frames f-99..f: PRC (199-f)/100 over the radio, (f-199)/100 after it.
TEST(Prc, SlidingWindowHighAndLowIntervals) {
  AnalyticsOptions o;
  o.prc_window_s = 10;
  ZoneSequence seq(10);
  seq.zone("road_center", 100).zone("radio", 100).zone("road_center", 100);
  const MonitorRun run = run_monitor(seq, o);
  EXPECT_NEAR(run.stats.prc, 200 / 300.0, 1e-12);
  EXPECT_NEAR(run.stats.prc_window_min, 0, 1e-12);
  EXPECT_NEAR(run.stats.prc_window_max, 1, 1e-12);

  const std::vector<Reported> high = run.completed_of(event_kind::kPrcHigh);
  ASSERT_EQ(high.size(), 2u);
  EXPECT_EQ(high[0].event.start_frame, 99);  // the first full window
  EXPECT_EQ(high[0].event.end_frame, 108);   // 91 %: last above 90 %
  EXPECT_NEAR(high[0].event.end_s, 10.9, 1e-9);
  EXPECT_NEAR(high[0].event.value, 1.0, 1e-12);
  EXPECT_EQ(high[0].at_frame, 109);
  EXPECT_EQ(high[1].event.start_frame, 290);
  EXPECT_EQ(high[1].event.end_frame, 299);
  EXPECT_EQ(high[1].at_frame, -1);  // still holding at the end

  const std::vector<Reported> low = run.completed_of(event_kind::kPrcLow);
  ASSERT_EQ(low.size(), 1u);
  EXPECT_EQ(low[0].event.start_frame, 180);  // 19 %; frame 179 has exactly 20 %
  EXPECT_EQ(low[0].event.end_frame, 218);
  EXPECT_NEAR(low[0].event.value, 0.0, 1e-12);
  EXPECT_EQ(low[0].at_frame, 219);
  const std::vector<Reported> on = run.onsets_of(event_kind::kPrcLow);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(on[0].at_frame, 180);
  EXPECT_NEAR(on[0].event.value, 0.19, 1e-12);
  ASSERT_EQ(run.onsets_of(event_kind::kPrcHigh).size(), 2u);
  EXPECT_EQ(run.onsets_of(event_kind::kPrcHigh)[0].at_frame, 99);
}

TEST(Prc, NoWindowIsJudgedBeforeTheSessionSpansIt) {
  AnalyticsOptions o;
  o.prc_window_s = 10;
  ZoneSequence seq(10);
  seq.zone("road_center", 99);
  const MonitorRun run = run_monitor(seq, o);
  EXPECT_TRUE(run.completed_of(event_kind::kPrcHigh).empty());
  EXPECT_TRUE(std::isnan(run.stats.prc_window_min));
  EXPECT_TRUE(std::isnan(run.stats.prc_window_max));
  EXPECT_NEAR(run.stats.prc, 1.0, 1e-12);
}

// PRC is over valid frames only; a window with fewer than half its frames valid is not
// judged, which ends the prc_high interval at frame 149 (50 of 100 valid).
TEST(Prc, WindowsWithTooFewValidFramesAreNotJudged) {
  AnalyticsOptions o;
  o.prc_window_s = 10;
  ZoneSequence seq(10);
  seq.zone("road_center", 100).invalid(60);
  const MonitorRun run = run_monitor(seq, o);
  const std::vector<Reported> high = run.completed_of(event_kind::kPrcHigh);
  ASSERT_EQ(high.size(), 1u);
  EXPECT_EQ(high[0].event.start_frame, 99);
  EXPECT_EQ(high[0].event.end_frame, 149);
  EXPECT_EQ(high[0].at_frame, 150);
  EXPECT_NEAR(run.stats.prc, 1.0, 1e-12);
  EXPECT_EQ(run.stats.valid_frames, 100);
  EXPECT_NEAR(run.stats.valid_s, 10.0, 1e-9);
  EXPECT_NEAR(run.stats.duration_s, 16.0, 1e-9);
}

TEST(Prc, OtherRoadZonesAreNotRoadCentre) {
  ZoneSequence seq(10);
  seq.zone("road_center", 30).zone("road_left", 10).invalid(10);
  EXPECT_NEAR(run_monitor(seq).stats.prc, 0.75, 1e-12);
}

}  // namespace
}  // namespace gazeflow
