// PERCLOS (the sliding window and the session shares), the closure-based blink parameters
// (closing, reopening, amplitude-velocity ratio, long blinks), the per-minute rows, the
// per-task fatigue statistics and the fatigue options' checks.
#include <gtest/gtest.h>

#include "engine/analytics/perclos_window.h"
#include "tests/engine/analytics/fatigue_sequence.h"

namespace gazeflow {
namespace {

using testing::FatigueRun;
using testing::FatigueSequence;
using testing::run_fatigue;

// 10 fps, a 2 s window (20 frames). Frame i has closure pattern[i % 10]: per 10 frames two at
// 1.0, one at 0.75, one at 0.5, six at 0: P80 0.2, P70 0.3, EM (2 + 0.75 + 0.5) / 10.
TEST(PerclosWindow, SharesOverAFullWindowAndNaNBefore) {
  const double pattern[10] = {0, 1.0, 1.0, 0.75, 0.5, 0, 0, 0, 0, 0};
  PerclosWindow w(2.0, 0.5);
  for (int i = 0; i < 40; ++i) {
    const PerclosWindow::Value v = w.add(i / 10.0, 0.1, pattern[i % 10]);
    if (i < 19) {
      EXPECT_TRUE(std::isnan(v.p80)) << i;
      EXPECT_TRUE(std::isnan(v.p70)) << i;
      EXPECT_TRUE(std::isnan(v.em)) << i;
      continue;
    }
    // Windows ending at the end of a 10-frame block hold whole blocks only.
    if (i % 10 == 9) {
      EXPECT_NEAR(v.p80, 0.2, 1e-12) << i;
      EXPECT_NEAR(v.p70, 0.3, 1e-12) << i;
      EXPECT_NEAR(v.em, 0.325, 1e-12) << i;
    }
  }
  // At frame 40 the window is frames 21..40: frame 40 is closure 0, frame 20 dropped (0).
  const PerclosWindow::Value v = w.add(4.0, 0.1, 0);
  EXPECT_NEAR(v.p80, 0.2, 1e-12);
  // Frame 41 (closure 1.0) replaces frame 21 (1.0); frame 42's 1.0 replaces 22's.
  EXPECT_NEAR(w.add(4.1, 0.1, 0).p80, 3 / 20.0, 1e-12);
}

TEST(PerclosWindow, UnknownFramesAreNotCountedAndTooFewAreNotJudged) {
  PerclosWindow w(2.0, 0.5);
  PerclosWindow::Value v;
  // 10 known frames at 1.0 then 10 unknown: half the window known, all of them closed.
  for (int i = 0; i < 20; ++i) v = w.add(i / 10.0, 0.1, i < 10 ? 1.0 : NAN);
  EXPECT_NEAR(v.p80, 1.0, 1e-12);
  EXPECT_NEAR(v.em, 1.0, 1e-12);
  // One more unknown frame: 9 known of 20 < 0.5.
  v = w.add(2.0, 0.1, NAN);
  EXPECT_TRUE(std::isnan(v.p80));
}

TEST(Perclos, SessionSharesAndWindowMaximum) {
  AnalyticsOptions o;
  o.perclos_window_s = 2;
  FatigueSequence seq(10);
  // 3 s: 1 s open, 1 s at 0.75 (P70, not P80), 1 s shut (a microsleep), then 2 s unknown.
  seq.open(10).closed(10, 0.75).closed(10, 1.0).closed(20, NAN);
  const FatigueRun run = run_fatigue(seq, o);
  const FatigueStatistics& f = run.stats.fatigue;
  EXPECT_EQ(f.frames, 50);
  EXPECT_EQ(f.closure_known_frames, 30);
  EXPECT_NEAR(f.perclos, 10 / 30.0, 1e-12);
  EXPECT_NEAR(f.perclos_p70, 20 / 30.0, 1e-12);
  EXPECT_NEAR(f.closure_mean, (7.5 + 10) / 30, 1e-12);
  // The window ending at frame 29 holds 10 frames at 0.75 and 10 shut: P80 0.5; later
  // windows have fewer known frames, all shut, until less than half are known.
  EXPECT_NEAR(f.perclos_window_max, 1.0, 1e-12);
}

TEST(Perclos, HighWindowedPerclosIsAnIntervalEventWithItsMaximum) {
  AnalyticsOptions o;
  o.perclos_window_s = 2;  // 20 frames at 10 fps; perclos_high 0.15: more than 3 of 20
  FatigueSequence seq(10);
  seq.open(20);
  for (int i = 0; i < 4; ++i) seq.closed(1).open(4);  // 4 shut frames in 20
  seq.open(40);
  const FatigueRun run = run_fatigue(seq, o);
  const auto on = run.onsets_of(event_kind::kPerclosHigh);
  const auto done = run.completed_of(event_kind::kPerclosHigh);
  ASSERT_EQ(on.size(), 1u);
  ASSERT_EQ(done.size(), 1u);
  // Shut frames at 20, 25, 30, 35: the 4th makes 4/20 = 0.2 at frame 35; it holds while the
  // window (frames f-19..f) keeps all four, up to frame 39, and at 40 frame 20 leaves it (3/20).
  EXPECT_EQ(on[0].at_frame, 35);
  EXPECT_EQ(done[0].event.start_frame, 35);
  EXPECT_EQ(done[0].event.end_frame, 39);
  EXPECT_EQ(done[0].at_frame, 40);
  EXPECT_NEAR(done[0].event.value, 0.2, 1e-12);
  EXPECT_EQ(run.stats.event_counts.at(event_kind::kPerclosHigh), 1);
}

// The shaped blink of docs/analytics.md at 30 fps: closed (>= 0.7) at frames 5..9.
TEST(BlinkParameters, ClosingReopeningAmplitudeVelocityRatio) {
  FatigueSequence seq(30);
  seq.open(10).closures({0.3, 0.6, 0.9, 1.0, 1.0, 0.9, 0.7, 0.5, 0.3, 0.1}).open(20);
  // Frames 10..19 are the shape: closed 12..16.
  const FatigueRun run = run_fatigue(seq);
  const BlinkParameters& b = run.stats.fatigue.blinks;
  ASSERT_EQ(b.count, 1);
  EXPECT_NEAR(b.duration_mean_s, 5 / 30.0, 1e-9);
  EXPECT_NEAR(b.duration_p90_s, 5 / 30.0, 1e-9);
  // Closing: from frame 9 (the last open frame not above its predecessor) to frame 12 (0.9).
  EXPECT_NEAR(b.closing_mean_s, 3 / 30.0, 1e-9);
  // Reopening: from frame 15 (last >= 0.8) to frame 19 (0.1 < open_below).
  EXPECT_NEAR(b.reopening_mean_s, 4 / 30.0, 1e-9);
  // Amplitude 1.0, peak velocity 0.3 per frame = 9 /s.
  EXPECT_NEAR(b.avr_mean_s, 1.0 / 9.0, 1e-9);
  EXPECT_EQ(b.long_share, 0);
  EXPECT_TRUE(run.completed_of(event_kind::kMicrosleep).empty());
}

TEST(BlinkParameters, ASquintBeforeTheBlinkIsNotPartOfTheClosing) {
  FatigueSequence seq(30);
  // The squint (0.35) is below closure_bridge_above: the lids open from the blink into it.
  seq.open(10).closed(30, 0.35).closures({0.9, 1.0, 0.8, 0.35}).closed(30, 0.35).open(10);
  const FatigueRun run = run_fatigue(seq);
  const BlinkParameters& b = run.stats.fatigue.blinks;
  ASSERT_EQ(b.count, 1);
  EXPECT_NEAR(b.closing_mean_s, 1 / 30.0, 1e-9);    // from the last 0.35 frame
  EXPECT_NEAR(b.reopening_mean_s, 1 / 30.0, 1e-9);  // to the first 0.35 frame after
  EXPECT_NEAR(b.avr_mean_s, 0.65 / (0.55 * 30), 1e-9);  // amplitude 1 - 0.35
}

TEST(BlinkParameters, ALongBlinkIsABlinkNotAMicrosleep) {
  FatigueSequence seq(30);
  seq.open(30).closed(18).open(30);  // 0.6 s
  const FatigueRun run = run_fatigue(seq);
  const BlinkParameters& b = run.stats.fatigue.blinks;
  EXPECT_EQ(b.count, 1);
  EXPECT_NEAR(b.duration_mean_s, 0.6, 1e-9);
  EXPECT_EQ(b.long_share, 1.0);
  EXPECT_TRUE(run.completed_of(event_kind::kMicrosleep).empty());
  EXPECT_TRUE(run.onsets_of(event_kind::kMicrosleep).empty());
  EXPECT_EQ(run.stats.fatigue.microsleeps, 0);
  EXPECT_NEAR(run.stats.fatigue.closed_max_s, 0.6, 1e-9);
}

// 10 fps, 150 s: minute 0 has three 0.3 s blinks, minute 1 one 0.6 s blink, the half minute 2
// two 0.2 s blinks.
TEST(BlinkParameters, PerMinuteRowsAndSessionStatistics) {
  FatigueSequence seq(10);
  seq.open(100).closed(3).open(100).closed(3).open(100).closed(3).open(291);  // 600 frames
  seq.open(200).closed(6).open(394);                                          // 600
  seq.open(100).closed(2).open(100).closed(2).open(96);                       // 300
  ASSERT_EQ(seq.size(), 1500);
  const FatigueRun run = run_fatigue(seq);
  const FatigueStatistics& f = run.stats.fatigue;
  ASSERT_EQ(f.minutes.size(), 3u);
  EXPECT_EQ(f.minutes[0].minute, 0);
  EXPECT_EQ(f.minutes[0].blinks, 3);
  EXPECT_NEAR(f.minutes[0].blink_rate_per_min, 3, 1e-9);
  EXPECT_NEAR(f.minutes[0].blink_duration_mean_s, 0.3, 1e-9);
  EXPECT_EQ(f.minutes[0].long_blink_share, 0);
  EXPECT_NEAR(f.minutes[0].perclos, 9 / 600.0, 1e-12);
  EXPECT_EQ(f.minutes[1].blinks, 1);
  EXPECT_EQ(f.minutes[1].long_blink_share, 1);
  EXPECT_NEAR(f.minutes[1].perclos, 6 / 600.0, 1e-12);
  EXPECT_EQ(f.minutes[2].minute, 2);
  EXPECT_EQ(f.minutes[2].blinks, 2);
  EXPECT_NEAR(f.minutes[2].blink_rate_per_min, 4, 1e-9);  // 2 in half a minute
  EXPECT_NEAR(f.minutes[2].perclos, 4 / 300.0, 1e-12);

  EXPECT_EQ(f.blinks.count, 6);
  EXPECT_NEAR(f.blinks.rate_per_min, 6 / 2.5, 1e-9);
  EXPECT_NEAR(f.blinks.duration_mean_s, (0.9 + 0.6 + 0.4) / 6, 1e-9);
  // Sorted 0.2 0.2 0.3 0.3 0.3 0.6: rank 0.9 * 5 = 4.5, between 0.3 and 0.6.
  EXPECT_NEAR(f.blinks.duration_p90_s, 0.45, 1e-9);
  EXPECT_NEAR(f.blinks.long_share, 1 / 6.0, 1e-12);
  EXPECT_NEAR(f.blinks.closing_mean_s, 0.1, 1e-9);  // 0 -> 1 in one frame
  EXPECT_NEAR(f.perclos, 19 / 1500.0, 1e-12);
  EXPECT_FALSE(std::isnan(f.perclos_window_max));  // 150 s span the 60 s window
}

TEST(FatigueTasks, BlinksPerclosAndEventsPerTaskInterval) {
  FatigueSequence seq(10);
  seq.open(50).closed(3).open(47);    // 0..10 s: one blink
  seq.open(20).closed(15).open(65);   // 10..20 s: a 1.5 s microsleep
  std::vector<TaskInterval> tasks = {{"first", 0, 10, ""}, {"second", 10, 20, ""},
                                     {"instant", 5, NAN, ""}};
  const FatigueRun run = run_fatigue(seq, {}, tasks);
  ASSERT_EQ(run.stats.tasks.size(), 3u);
  const FatigueStatistics& a = run.stats.tasks[0].fatigue;
  const FatigueStatistics& b = run.stats.tasks[1].fatigue;
  EXPECT_EQ(a.frames, 100);
  EXPECT_EQ(a.blinks.count, 1);
  EXPECT_NEAR(a.blinks.rate_per_min, 6, 1e-9);
  EXPECT_EQ(a.microsleeps, 0);
  EXPECT_NEAR(a.perclos, 0.03, 1e-12);
  EXPECT_EQ(b.blinks.count, 0);
  EXPECT_EQ(b.microsleeps, 1);
  EXPECT_NEAR(b.perclos, 0.15, 1e-12);
  EXPECT_NEAR(b.closed_max_s, 1.5, 1e-9);
  EXPECT_TRUE(b.minutes.empty());
  EXPECT_TRUE(b.episodes.empty());
  EXPECT_EQ(run.stats.tasks[2].fatigue.frames, 0);
  EXPECT_TRUE(std::isnan(run.stats.tasks[2].fatigue.perclos));
  EXPECT_EQ(run.stats.fatigue.microsleeps, 1);
  EXPECT_EQ(run.stats.fatigue.blinks.count, 1);
}

TEST(FatigueOptions, CheckRejectsBadValues) {
  EXPECT_TRUE(AnalyticsOptions{}.Check().ok());
  auto fails = [](auto change) {
    AnalyticsOptions o;
    change(o);
    return !o.Check().ok();
  };
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.closed_at = 0.1; }));  // below open_below
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.shut_at = 0.6; }));    // below closed_at
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.shut_at = 1.2; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.open_below = 0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.closed_at = NAN; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.perclos_high = 1.5; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.perclos_min_coverage = 0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.perclos_window_s = -1; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.microsleep_s = 3.0; }));  // not < sleep_s
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.long_blink_s = 1.0; }));  // not < microsleep
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.closure_gap_s = -0.1; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.closure_gap_s = 1.0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.nod_drop_deg = 0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.nod_closed_share = 0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.unresponsive_s = INFINITY; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.unresponsive_levels = 0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.still_eye_deg = 0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.still_smooth_s = 3.0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.lost_drop_s = 0; }));
  EXPECT_TRUE(fails([](AnalyticsOptions& o) { o.drowsy_hold_s = -1; }));
  std::unique_ptr<DistractionMonitor> m;
  AnalyticsOptions o;
  o.sleep_s = 0.5;
  EXPECT_FALSE(DistractionMonitor::Create(o, {}, &m).ok());
}

}  // namespace
}  // namespace gazeflow
