// Fatigue scores: lid-closure error and coverage, PERCLOS per window, fatigue events matched
// by onset and duration, false alarms per hour, eval.json and the table, --perclos-window.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/analytics/analyse_offline.h"
#include "host/eval/eval_output.h"
#include "host/eval/evaluator.h"
#include "host/eval/fatigue_metrics.h"
#include "host/io/json.h"
#include "host/sim/simulator.h"
#include "tests/host/eval/eval_fixtures.h"

namespace gazeflow {
namespace {

const double kNaN = std::nan("");

TEST(FatigueEval, ClosureErrorOverFramesKnownOnBothSidesPerEye) {
  ClosureSeries t, e;
  t.right = {0.0, 0.2, 1.0, 0.5};
  t.left = {0.0, 0.2, 1.0, 0.5};
  t.mean = {0.0, 0.2, 1.0, 0.5};
  e.right = {0.1, 0.3, kNaN, kNaN};
  e.left = {0.0, kNaN, 0.6, kNaN};
  e.mean = {0.05, 0.3, 0.6, kNaN};
  const ClosureEval c = closure_error(t, e);
  EXPECT_EQ(c.frames_after_init, 4);
  EXPECT_EQ(c.frames, 3);
  EXPECT_DOUBLE_EQ(c.coverage, 0.75);
  EXPECT_NEAR(c.mean_abs_err, (0.05 + 0.1 + 0.4) / 3, 1e-12);
  EXPECT_EQ(c.frames_right, 2);
  EXPECT_NEAR(c.mean_abs_err_right, 0.1, 1e-12);
  EXPECT_EQ(c.frames_left, 2);
  EXPECT_NEAR(c.mean_abs_err_left, 0.2, 1e-12);
  const ClosureEval none = closure_error(t, ClosureSeries{{kNaN}, {kNaN}, {kNaN, kNaN}});
  EXPECT_EQ(none.frames, 0);
  EXPECT_TRUE(std::isnan(none.mean_abs_err));
  EXPECT_EQ(none.coverage, 0);
}

// 25 s at 30 fps, windows of 10 s: in window 1 (0-10 s) the truth is shut for 90 frames of 300
// (P80 0.3) and the estimate for 60 (0.2); in window 2 (10-20 s) both for 30 (0.1); the last 5 s
// do not fill a window.
TEST(FatigueEval, PerclosComparedAtTheEndOfEachFullWindow) {
  std::vector<double> times, truth, est;
  for (int i = 0; i < 750; ++i) {
    times.push_back(i / 30.0);
    const bool w1 = i < 300, t_shut = w1 ? i >= 100 && i < 190 : i >= 400 && i < 430;
    const bool e_shut = w1 ? i >= 100 && i < 160 : i >= 400 && i < 430;
    truth.push_back(t_shut ? 0.95 : 0.1);
    est.push_back(e_shut ? 0.85 : 0.2);
  }
  PerclosEval p = perclos_windows(times, truth, est, 10);
  ASSERT_EQ(p.windows.size(), 2u);
  EXPECT_NEAR(p.windows[0].start_s, 0, 1e-9);
  EXPECT_NEAR(p.windows[0].end_s, 10, 1e-9);
  EXPECT_NEAR(p.windows[0].truth, 0.3, 1e-12);
  EXPECT_NEAR(p.windows[0].estimate, 0.2, 1e-12);
  EXPECT_NEAR(p.windows[0].abs_err_points, 10, 1e-9);
  EXPECT_NEAR(p.windows[1].start_s, 10, 1e-9);
  EXPECT_NEAR(p.windows[1].truth, 0.1, 1e-12);
  EXPECT_NEAR(p.windows[1].abs_err_points, 0, 1e-9);
  EXPECT_EQ(p.scored, 2);
  EXPECT_NEAR(p.max_abs_err_points, 10, 1e-9);
  EXPECT_NEAR(p.mean_abs_err_points, 5, 1e-9);
  // The estimate's closure unknown on 200 frames of window 2: not judged there.
  for (int i = 300; i < 500; ++i) est[i] = kNaN;
  p = perclos_windows(times, truth, est, 10);
  ASSERT_EQ(p.windows.size(), 2u);
  EXPECT_NEAR(p.windows[1].truth, 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(p.windows[1].estimate));
  EXPECT_TRUE(std::isnan(p.windows[1].abs_err_points));
  EXPECT_EQ(p.scored, 1);
  EXPECT_NEAR(p.max_abs_err_points, 10, 1e-9);
  EXPECT_NEAR(p.mean_abs_err_points, 10, 1e-9);
  // A window longer than the session: none.
  p = perclos_windows(times, truth, est, 60);
  EXPECT_TRUE(p.windows.empty());
  EXPECT_EQ(p.scored, 0);
  EXPECT_TRUE(std::isnan(p.max_abs_err_points));
}

Event ev(const char* kind, double start, double duration) {
  Event e;
  e.kind = kind;
  e.start_s = start;
  e.end_s = start + duration;
  return e;
}

TEST(FatigueEval, EventsMatchByKindOnsetWithinToleranceAndDurationWithinAShare) {
  const std::vector<Event> truth{ev("microsleep", 10.0, 2.0), ev("microsleep", 20.0, 1.5),
                                 ev("sleep", 30.0, 4.0)};
  // Onset 0.29 s late, 1.2 x as long: a match; onset 0.31 s early: none; 1.25 x as long: none.
  FatigueEventMatch m = match_fatigue_events(
      "microsleep", truth, {ev("microsleep", 10.29, 2.4), ev("microsleep", 19.69, 1.5)}, 0.3, 0.2);
  EXPECT_EQ(m.truth, 2);
  EXPECT_EQ(m.estimated, 2);
  EXPECT_EQ(m.found, 1);
  EXPECT_DOUBLE_EQ(m.recall, 0.5);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  m = match_fatigue_events("microsleep", truth, {ev("microsleep", 10.0, 2.5)}, 0.3, 0.2);
  EXPECT_EQ(m.found, 0);
  EXPECT_DOUBLE_EQ(m.precision, 0);
  // Another kind never matches; one estimate matches one true event only.
  m = match_fatigue_events("sleep", truth, {ev("microsleep", 30.0, 4.0)}, 0.3, 0.2);
  EXPECT_EQ(m.truth, 1);
  EXPECT_EQ(m.estimated, 0);
  EXPECT_EQ(m.found, 0);
  EXPECT_TRUE(std::isnan(m.precision));
  const std::vector<Event> twins{ev("nod", 5.0, 1.0), ev("nod", 5.1, 1.0)};
  const std::vector<Event> est{ev("nod", 5.05, 1.0), ev("unresponsive", 5.05, 1.0)};
  std::vector<bool> matched;
  m = match_fatigue_events("nod", twins, est, 0.3, 0.2, &matched);
  EXPECT_EQ(m.found, 1);
  EXPECT_DOUBLE_EQ(m.recall, 0.5);
  EXPECT_DOUBLE_EQ(m.precision, 1);
  ASSERT_EQ(matched.size(), 2u);
  EXPECT_TRUE(matched[0]);
  EXPECT_FALSE(matched[1]);
}

// 40 s at 30 fps: the head sways (not still), the eyes glance about, and the lids stay shut
// for 1.5 s from 12 s (frames 360-404): one true microsleep.
std::vector<TruthRow> drowsy_truth() {
  std::vector<TruthRow> truth;
  for (int i = 0; i < 1200; ++i) {
    TruthRow t;
    t.frame = i;
    t.time_s = i / 30.0;
    t.yaw_deg = 6 * std::sin(2 * M_PI * 0.4 * t.time_s);
    t.pitch_deg = 3 * std::sin(2 * M_PI * 0.27 * t.time_s + 1);
    t.tz_mm = 700;
    t.eye_yaw_deg = 10 * std::sin(2 * M_PI * 0.5 * t.time_s);
    t.eye_open = i >= 360 && i < 405 ? 0.0 : 0.9;
    t.closure_right = t.closure_left = 1 - t.eye_open;
    t.zone = "road_center";
    truth.push_back(t);
  }
  return truth;
}

// poses_from_truth with the closure of each eye given (the combined one their mean).
std::vector<PoseRow> with_closure(const std::vector<TruthRow>& truth) {
  auto poses = testing::poses_from_truth(truth, 0);
  for (size_t i = 0; i < poses.size(); ++i) {
    poses[i].eye_yaw_deg = truth[i].eye_yaw_deg;
    poses[i].eye_pitch_deg = truth[i].eye_pitch_deg;
    poses[i].closure_right = truth[i].closure_right;
    poses[i].closure_left = truth[i].closure_left;
    poses[i].closure = 0.5 * (truth[i].closure_right + truth[i].closure_left);
  }
  return poses;
}

const FatigueEventMatch& kind(const FatigueEval& f, const std::string& k) {
  for (const FatigueEventMatch& m : f.events)
    if (m.kind == k) return m;
  static const FatigueEventMatch none;
  ADD_FAILURE() << "no " << k;
  return none;
}

TEST(FatigueEval, PerfectEstimateMatchesTheMicrosleepAndScoresZero) {
  const auto truth = drowsy_truth();
  EvalOptions o;
  o.perclos_window_s = 10;
  EvalReport r;
  ASSERT_TRUE(evaluate_rows(truth, with_closure(truth), 0, o, &r).ok());
  const FatigueEval& f = r.fatigue;
  ASSERT_TRUE(f.available);
  EXPECT_EQ(f.closure.frames, 1200);
  EXPECT_DOUBLE_EQ(f.closure.coverage, 1);
  EXPECT_NEAR(f.closure.mean_abs_err, 0, 1e-12);
  EXPECT_NEAR(f.closure.mean_abs_err_right, 0, 1e-12);
  ASSERT_EQ(f.perclos.windows.size(), 4u);
  EXPECT_EQ(f.perclos.scored, 4);
  EXPECT_NEAR(f.perclos.windows[1].truth, 45.0 / 300, 1e-12);
  EXPECT_NEAR(f.perclos.max_abs_err_points, 0, 1e-9);
  EXPECT_NEAR(f.perclos.session_truth, 45.0 / 1200, 1e-12);
  EXPECT_NEAR(f.perclos.session_diff_points, 0, 1e-9);
  ASSERT_EQ(f.events.size(), 5u);
  const FatigueEventMatch& ms = kind(f, "microsleep");
  EXPECT_EQ(ms.truth, 1);
  EXPECT_EQ(ms.found, 1);
  EXPECT_DOUBLE_EQ(ms.recall, 1);
  EXPECT_DOUBLE_EQ(ms.precision, 1);
  EXPECT_EQ(kind(f, "sleep").truth, 0);
  EXPECT_EQ(f.false_alarms, 0);
  EXPECT_NEAR(f.hours, 40.0 / 3600, 1e-9);
  EXPECT_EQ(f.false_alarms_per_hour, 0);
  // The distraction scores leave the fatigue kinds to FatigueEval.
  for (const EventMatch& m : r.distraction.events) EXPECT_FALSE(is_fatigue_kind(m.kind)) << m.kind;
}

TEST(FatigueEval, MissedAndInventedClosuresCountAsMissesAndFalseAlarms) {
  const auto truth = drowsy_truth();
  auto poses = with_closure(truth);
  // The estimate sees the lids 0.1 open-er everywhere, misses the true microsleep (reads it
  // half closed) and invents a 2 s closure from 30 s (frames 900-959).
  for (int i = 0; i < 1200; ++i) {
    double c = std::max(0.0, poses[i].closure - 0.1);
    if (i >= 360 && i < 405) c = 0.5;
    if (i >= 900 && i < 960) c = 1.0;
    poses[i].closure = poses[i].closure_right = c;
    poses[i].closure_left = kNoValue;  // the left eye unmeasured
  }
  EvalOptions o;
  o.perclos_window_s = 10;
  EvalReport r;
  ASSERT_TRUE(evaluate_rows(truth, poses, 0, o, &r).ok());
  const FatigueEval& f = r.fatigue;
  ASSERT_TRUE(f.available);
  // |error| 0.1 on 1095 frames, 0.5 on the 45 microsleep frames, 1.0 - 0.1 on the 60 invented.
  EXPECT_NEAR(f.closure.mean_abs_err, (1095 * 0.1 + 45 * 0.5 + 60 * 0.9) / 1200, 1e-9);
  EXPECT_EQ(f.closure.frames_left, 0);
  EXPECT_TRUE(std::isnan(f.closure.mean_abs_err_left));
  // Window 2 (10-20 s): truth 45 shut frames of 300, estimate none; window 4 (30-40 s): the
  // reverse with 60.
  ASSERT_EQ(f.perclos.windows.size(), 4u);
  EXPECT_NEAR(f.perclos.windows[1].abs_err_points, 15, 1e-9);
  EXPECT_NEAR(f.perclos.windows[3].abs_err_points, 20, 1e-9);
  EXPECT_NEAR(f.perclos.max_abs_err_points, 20, 1e-9);
  EXPECT_NEAR(f.perclos.mean_abs_err_points, 35.0 / 4, 1e-9);
  EXPECT_NEAR(f.perclos.session_diff_points, 100 * (60.0 - 45.0) / 1200, 1e-9);
  const FatigueEventMatch& ms = kind(f, "microsleep");
  EXPECT_EQ(ms.truth, 1);
  EXPECT_EQ(ms.estimated, 1);
  EXPECT_EQ(ms.found, 0);
  EXPECT_DOUBLE_EQ(ms.recall, 0);
  EXPECT_DOUBLE_EQ(ms.precision, 0);
  EXPECT_GE(f.false_alarms, 1);  // the invented microsleep (a nod or stare could add more)
  EXPECT_NEAR(f.false_alarms_per_hour, f.false_alarms / (40.0 / 3600), 1e-6);

  // eval.json and the table carry the scores.
  json::Value v;
  ASSERT_TRUE(json::parse(eval_report_json(r), &v).ok());
  const json::Value* fat = v.find("fatigue");
  ASSERT_TRUE(fat && fat->is_object());
  EXPECT_NEAR(fat->find("closure")->find("mean_abs_err")->number, f.closure.mean_abs_err, 1e-9);
  EXPECT_EQ(fat->find("closure")->find("coverage")->number, 1.0);
  EXPECT_TRUE(fat->find("closure")->find("left")->find("mean_abs_err")->is_null());
  const json::Value* pc = fat->find("perclos");
  EXPECT_EQ(pc->find("window_s")->number, 10);
  EXPECT_EQ(pc->find("windows")->array.size(), 4u);
  EXPECT_NEAR(pc->find("max_abs_err_points")->number, 20, 1e-9);
  EXPECT_NE(pc->find("session")->find("truth"), nullptr);
  const json::Value* micro = fat->find("events")->find("microsleep");
  ASSERT_NE(micro, nullptr);
  EXPECT_EQ(micro->find("truth")->number, 1);
  EXPECT_EQ(micro->find("found")->number, 0);
  for (const char* k : {"sleep", "nod", "unresponsive", "perclos_high"})
    EXPECT_NE(fat->find("events")->find(k), nullptr) << k;
  EXPECT_EQ(fat->find("false_alarms")->find("count")->number, f.false_alarms);
  const std::string table = format_eval_table(r);
  EXPECT_NE(table.find("lid closure: mean |error|"), std::string::npos) << table;
  EXPECT_NE(table.find("per 10 s window"), std::string::npos) << table;
  EXPECT_NE(table.find("false fatigue alarms"), std::string::npos) << table;
}

TEST(FatigueEval, NotAvailableWithoutAnEstimatedClosureAndOptionsChecked) {
  const auto truth = drowsy_truth();
  EvalReport r;
  ASSERT_TRUE(evaluate_rows(truth, testing::poses_from_truth(truth, 0), 0, EvalOptions{}, &r).ok());
  EXPECT_FALSE(r.fatigue.available);
  json::Value v;
  ASSERT_TRUE(json::parse(eval_report_json(r), &v).ok());
  ASSERT_NE(v.find("fatigue"), nullptr);
  EXPECT_TRUE(v.find("fatigue")->is_null());
  EXPECT_EQ(format_eval_table(r).find("lid closure"), std::string::npos);
  EvalOptions bad;
  bad.perclos_window_s = 0;
  EXPECT_FALSE(bad.Check().ok());
  bad = EvalOptions{};
  bad.fatigue_duration_tolerance = -0.1;
  EXPECT_FALSE(bad.Check().ok());
}

// The simulator's drowsy session (truth only, nothing rendered), analysed as truth: its long
// closures are a microsleep and sleeps, its stare unresponsive; a perfect estimate matches
// every fatigue event of the truth and raises no false alarm.
TEST(FatigueEval, DrowsyScenarioTruthHasItsClosuresAndStareAsEvents) {
  SimOptions o;
  o.scenario = "drowsy";
  o.width = 348, o.height = 260, o.focal_px = 350;
  o.face_photo = "procedural";
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  std::vector<TruthRow> truth;
  std::vector<GazeSample> samples;
  for (int f = 0; f < sim->frame_count(); ++f) {
    truth.push_back(sim->truth(f));
    const TruthRow& t = truth.back();
    GazeSample g{t.frame, t.time_s, true, t.zone, t.eye_open};
    g.face = true;
    g.closure = t.closure();
    g.head_yaw_deg = t.yaw_deg, g.head_pitch_deg = t.pitch_deg;
    g.eye_yaw_deg = t.eye_yaw_deg, g.eye_pitch_deg = t.eye_pitch_deg;
    samples.push_back(g);
  }
  std::vector<Event> events;
  ASSERT_TRUE(analyse_offline(samples, AnalyticsOptions{}, {}, &events, nullptr).ok());
  const Scenario::Stare stare = sim->scenario().stare();
  ASSERT_TRUE(stare.active());
  int closures = 0, stares = 0;
  for (const Event& e : events) {
    if (!is_fatigue_kind(e.kind)) continue;
    std::printf("%-12s %6.2f - %6.2f s (%.2f s)\n", e.kind.c_str(), e.start_s, e.end_s,
                e.duration_s());
    closures += e.kind == "microsleep" || e.kind == "sleep";
    stares += e.kind == "unresponsive" && e.start_s < stare.t0 + 0.5 && e.end_s > stare.t1 - 0.5;
  }
  EXPECT_EQ(closures, 3);
  EXPECT_EQ(stares, 1);
  auto poses = testing::poses_from_truth(truth, 0);
  for (size_t i = 0; i < poses.size(); ++i) {
    poses[i].closure = poses[i].closure_right = poses[i].closure_left = truth[i].closure();
    poses[i].eye_yaw_deg = truth[i].eye_yaw_deg;
    poses[i].eye_pitch_deg = truth[i].eye_pitch_deg;
  }
  EvalReport r;
  ASSERT_TRUE(evaluate_rows(truth, poses, 0, EvalOptions{}, &r).ok());
  ASSERT_TRUE(r.fatigue.available);
  for (const FatigueEventMatch& m : r.fatigue.events) {
    EXPECT_EQ(m.found, m.truth) << m.kind;
    EXPECT_EQ(m.estimated, m.truth) << m.kind;
  }
  EXPECT_EQ(kind(r.fatigue, "unresponsive").truth >= 1, true);
  EXPECT_EQ(r.fatigue.false_alarms, 0);
}

}  // namespace
}  // namespace gazeflow
