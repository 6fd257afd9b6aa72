// Accuracy floors of the gaze chain (chapter 6) on simulator sessions: fixation zones, gaze
// direction, eye openness and blinks. Floors sit about 1.5x the error (or halfway from the
// measured score to 0) measured when they were set, given beside them.
#include <cmath>

#include "engine/analytics/event.h"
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
  // An alert driver: no microsleep, sleep, nod or unresponsive event (docs/analytics.md).
  ASSERT_TRUE(r.report.fatigue.available);
  EXPECT_EQ(r.report.fatigue.false_alarms, 0);
  EXPECT_LT(r.report.fatigue.closure.mean_abs_err, 0.2);  // 0.132 (15 s at seed 1)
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

// drowsy: the eyes stay shut for ~1.7 s and ~2.6 s in the first 22 s (truth eye_open < 0.5).
// After each long closure the eyes are measured again within 0.3 s of their reopening, and
// frames with the lids shut (truth eye_open < 0.05) are rarely measured as open eyes.
TEST(GazeAccuracy, EyesMeasuredAgainAfterEachLongClosure) {
  SimOptions so;
  so.scenario = "drowsy";
  so.seconds = 30;
  const E2eRun r = run_frames(so, 0, 660);
  ASSERT_EQ(r.poses.size(), r.truth.size());
  const int fps = 30, min_run = fps, reach = fps * 3 / 10;
  int closures = 0, shut_as_eyes = 0, shut = 0;  // frames with the lids shut
  for (size_t i = 0; i < r.truth.size();) {
    if (r.truth[i].eye_open >= 0.5) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < r.truth.size() && r.truth[j].eye_open < 0.5) ++j;
    for (size_t k = i; k < j; ++k) {
      if (r.truth[k].eye_open >= 0.05) continue;
      ++shut;
      shut_as_eyes += r.poses[k].gaze_source == "eyes";
    }
    if (static_cast<int>(j - i) >= min_run && j < r.truth.size()) {
      ++closures;
      bool measured = false;
      for (size_t k = j; k < std::min(r.truth.size(), j + reach) && !measured; ++k)
        measured = r.poses[k].gaze_source == "eyes";
      EXPECT_TRUE(measured) << "closure of frames " << i << "-" << j - 1;
    }
    i = j;
  }
  EXPECT_EQ(closures, 2);
  std::printf("lids shut: %d frames, %d of them measured as open eyes\n", shut, shut_as_eyes);
  EXPECT_LE(shut_as_eyes, shut * 12 / 100) << shut_as_eyes << " of " << shut;  // 10 of 128
}

const FatigueEventMatch* match_of(const FatigueEval& f, const std::string& kind) {
  for (const FatigueEventMatch& m : f.events)
    if (m.kind == kind) return &m;
  return nullptr;
}

// drowsy, the whole 30 s: a 1.5 s and a 2.5 s microsleep, a 3.6 s sleep with a nod, a 4.3 s
// unresponsive stare, heavy and drooping lids. The lid closure (docs/gaze.md "Lid closure")
// through the fatigue analytics (docs/analytics.md "Fatigue") finds each event as the truth
// gives it (onset within 0.3 s, duration within 20 %) and invents none.
TEST(FatigueAccuracy, DrowsyMicrosleepsSleepAndUnresponsive) {
  SimOptions so;
  so.scenario = "drowsy";
  so.seconds = 30;
  const E2eRun r = run_frames(so, 0, 900);
  const FatigueEval& f = r.report.fatigue;
  ASSERT_TRUE(f.available);
  for (const char* kind : {event_kind::kMicrosleep, event_kind::kSleep, event_kind::kUnresponsive}) {
    const FatigueEventMatch* m = match_of(f, kind);
    ASSERT_NE(m, nullptr) << kind;
    EXPECT_GE(m->truth, 1) << kind;
    EXPECT_GE(m->recall, 0.95) << kind;     // 1.00 (2 microsleeps, 1 sleep, 1 unresponsive)
    EXPECT_GE(m->precision, 0.95) << kind;  // 1.00
  }
  EXPECT_EQ(f.false_alarms, 0);
  EXPECT_LT(std::abs(f.perclos.session_diff_points), 3.0);  // -1.0 points (27.7 % true)
  EXPECT_LT(f.closure.mean_abs_err, 0.15);                  // 0.101
}

}  // namespace
}  // namespace gazeflow::e2e
