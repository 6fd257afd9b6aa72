// The `soak` scenario's hard cases (scenario.h): the head leaving the image sideways and
// downwards and turning away past 90 deg, then coming back to the road; hands passing and
// resting over the face; black frames. The older scenarios have none of them.
#include <algorithm>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "host/io/zones_yaml.h"
#include "host/sim/head_model.h"
#include "host/sim/scenario.h"
#include "sim_test_util.h"
#include "host/sim/simulator.h"

namespace gazeflow {
namespace {

std::unique_ptr<Scenario> make_scenario(const char* name, double seconds, uint32_t seed = 1) {
  SimOptions o;
  o.scenario = name;
  o.seconds = seconds;
  o.seed = seed;
  std::unique_ptr<Scenario> sc;
  const auto head = HeadModel::shared("procedural", nullptr);
  EXPECT_TRUE(Scenario::Create(o, default_cabin_zones(), head->gaze_origin(), &sc).ok()) << name;
  return sc;
}

// Pixels of the head seen by either camera in the last render (every other pixel).
int head_pixels(const Simulator& sim, const SimOptions& o) {
  int n = 0;
  for (SimCam cam : {SimCam::kRight, SimCam::kLeft})
    for (int y = 0; y < o.height; y += 2)
      for (int x = 0; x < o.width; x += 2) {
        cv::Vec3d X;
        SimObject obj;
        if (sim.point_at(cam, x, y, &X, &obj) && obj == kObjHead) ++n;
      }
  return n;
}

TEST(SimSoak, IsAcceptedButNotListedWithTheShortScenarios) {
  const auto& listed = sim_scenario_names();
  EXPECT_EQ(std::find(listed.begin(), listed.end(), "soak"), listed.end());
  const auto& long_names = sim_long_scenario_names();
  EXPECT_NE(std::find(long_names.begin(), long_names.end(), "soak"), long_names.end());
  SimOptions o;
  o.scenario = "soak";
  EXPECT_TRUE(o.Check().ok());
  const auto sc = make_scenario("soak", 0);
  EXPECT_DOUBLE_EQ(sc->duration_s(), 3600);
}

TEST(SimSoak, EveryBlockHasADepartureAHandAndBlackFrames) {
  const auto sc = make_scenario("soak", 600);
  std::map<SceneEventKind, int> count;
  double prev = -1;
  for (const SceneEvent& e : sc->events()) {
    ++count[e.kind];
    EXPECT_GE(e.t0, prev);  // time order
    prev = e.t0;
    EXPECT_LE(e.t0, e.away0);
    EXPECT_LE(e.away0, e.away1);
    EXPECT_LE(e.away1, e.t1);
    EXPECT_LT(e.t1, sc->duration_s());
    EXPECT_GT(e.t0, 2.0);  // after the frontal start
  }
  // Blocks of ~50 s: about a dozen of each in 10 minutes.
  for (SceneEventKind k : {SceneEventKind::kLeanOut, SceneEventKind::kBendDown,
                           SceneEventKind::kTurnAway, SceneEventKind::kHandPass,
                           SceneEventKind::kHandHold})
    EXPECT_GE(count[k], 2) << scene_event_name(k);
  EXPECT_GE(count[SceneEventKind::kBlack], 16);
  const int departures = count[SceneEventKind::kLeanOut] + count[SceneEventKind::kBendDown] +
                         count[SceneEventKind::kTurnAway];
  EXPECT_GE(departures, 9);
  EXPECT_LE(departures, 16);
  // Frontal and neutral at the start, like every scenario.
  for (double t = 0; t <= 1.2; t += 0.05) {
    const SceneState s = sc->at(t);
    EXPECT_EQ(s.head.yaw_deg, 0);
    EXPECT_EQ(s.head.pitch_deg, 0);
    EXPECT_FALSE(s.black);
    EXPECT_FALSE(s.hand);
  }
  // Short and long absences (every third one 6-10 s away).
  int long_away = 0;
  for (const SceneEvent& e : sc->events())
    if (e.departure()) long_away += e.away1 - e.away0 >= 6;
  EXPECT_GE(long_away, 3);
}

TEST(SimSoak, SameSeedSameTimeLineOtherSeedOther) {
  const auto a = make_scenario("soak", 300, 7), b = make_scenario("soak", 300, 7),
             c = make_scenario("soak", 300, 8);
  ASSERT_EQ(a->events().size(), b->events().size());
  for (size_t i = 0; i < a->events().size(); ++i) {
    EXPECT_EQ(a->events()[i].t0, b->events()[i].t0);
    EXPECT_EQ(a->events()[i].kind, b->events()[i].kind);
  }
  for (double t = 0; t < 300; t += 0.37) EXPECT_EQ(a->at(t).head.yaw_deg, b->at(t).head.yaw_deg);
  EXPECT_NE(a->events()[0].t0, c->events()[0].t0);
}

TEST(SimSoak, TheHeadLeavesBothImagesOrTurnsAwayAndComesBackToTheRoad) {
  SimOptions o = test::reduced_options("soak", 4);  // same geometry, 348x260
  o.seconds = 400;
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  cv::Mat l, r;
  TruthRow truth;
  sim->render(0, &l, &r, &truth);
  const int frontal = head_pixels(*sim, o);
  EXPECT_GT(frontal, 1000);
  int checked[3] = {0, 0, 0};
  for (const SceneEvent& e : sim->scenario().events()) {
    if (!e.departure()) continue;
    const int k = static_cast<int>(e.kind);
    // Fully away over [away0, away1].
    for (double t : {e.away0 + 0.05, 0.5 * (e.away0 + e.away1), e.away1 - 0.05}) {
      const SceneState s = sim->scenario().at(t);
      if (e.kind == SceneEventKind::kTurnAway) {
        EXPECT_GE(std::abs(s.head.yaw_deg), 110) << t;
      } else if (checked[k] < 3) {
        sim->render_state(s, 1, &l, &r);
        EXPECT_EQ(head_pixels(*sim, o), 0) << scene_event_name(e.kind) << " at " << t;
      }
    }
    if (e.kind == SceneEventKind::kTurnAway && checked[k] < 3) {
      // Still in the image: the back of the head.
      sim->render_state(sim->scenario().at(0.5 * (e.away0 + e.away1)), 1, &l, &r);
      EXPECT_GT(head_pixels(*sim, o), frontal / 3);
    }
    // Back at a driving pose: where it sat, looking ahead.
    const SceneState back = sim->scenario().at(e.t1 + 0.1);
    EXPECT_LT(std::abs(back.head_t[0]), 45) << e.t1;
    EXPECT_LT(std::abs(back.head_t[1]), 30) << e.t1;
    EXPECT_LT(std::abs(back.head.yaw_deg), 20) << e.t1;
    EXPECT_LT(std::abs(back.head.pitch_deg), 20) << e.t1;
    sim->render_state(back, 1, &l, &r);
    EXPECT_GT(head_pixels(*sim, o), frontal / 2);
    ++checked[k];
  }
  for (int k = 0; k < 3; ++k) EXPECT_GE(checked[k], 1) << k;
}

TEST(SimSoak, BlackFramesAreAllZeroInBothCamerasAndOccluded) {
  SimOptions o = test::reduced_options("soak", 4);
  o.seconds = 200;
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  int singles = 0, bursts = 0;
  for (const SceneEvent& e : sim->scenario().events()) {
    if (e.kind != SceneEventKind::kBlack) continue;
    const int f0 = static_cast<int>(std::ceil(e.t0 * o.fps)), f1 = static_cast<int>(std::ceil(e.t1 * o.fps));
    const int n = f1 - f0;
    ASSERT_GE(n, 1);
    (n == 1 ? singles : bursts)++;
    cv::Mat l, r;
    TruthRow t;
    for (int f : {f0, f1 - 1}) {
      sim->render(f, &l, &r, &t);
      ASSERT_EQ(l.size(), cv::Size(o.width, o.height));
      EXPECT_EQ(cv::countNonZero(l), 0) << f;
      EXPECT_EQ(cv::countNonZero(r), 0) << f;
      EXPECT_TRUE(t.occluded) << f;
      EXPECT_TRUE(sim->state(f).black);
    }
    for (int f : {f0 - 1, f1}) {  // the frames around it are lit
      sim->render(f, &l, &r, &t);
      EXPECT_GT(cv::mean(r)[0], 10) << f;
      EXPECT_FALSE(sim->state(f).black) << f;
    }
  }
  EXPECT_GE(singles, 2);
  EXPECT_GE(bursts, 2);
}

TEST(SimSoak, ARestingHandCoversTheFaceForTheWholeRestAndBarelyMoves) {
  SimOptions o = test::reduced_options("soak", 4);
  o.seconds = 300;
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  int holds = 0, occluded = 0, rest_frames = 0;
  for (const SceneEvent& e : sim->scenario().events()) {
    if (e.kind != SceneEventKind::kHandHold || holds >= 2) continue;
    ++holds;
    EXPECT_GE(e.away1 - e.away0, 1.5);
    EXPECT_FALSE(sim->scenario().at(e.t0 - 0.05).hand);
    EXPECT_FALSE(sim->scenario().at(e.t1 + 0.05).hand);
    const cv::Vec3d rest0 = sim->scenario().at(e.away0).hand_t;
    cv::Mat l, r;
    TruthRow t;
    for (int f = static_cast<int>(std::ceil((e.away0 + 0.1) * o.fps)); f / o.fps < e.away1 - 0.1;
         f += 6) {
      const SceneState s = sim->state(f);
      ASSERT_TRUE(s.hand) << f;
      EXPECT_LT(cv::norm(s.hand_t - rest0), 10) << f;  // a tremor, not a pass
      sim->render(f, &l, &r, &t);
      ++rest_frames;
      occluded += t.occluded;
    }
  }
  EXPECT_EQ(holds, 2);
  EXPECT_GT(rest_frames, 8);
  EXPECT_EQ(occluded, rest_frames);
}

TEST(SimSoak, TheOtherScenariosHaveNoScriptedEventsNorBlackFrames) {
  for (const auto& name : sim_scenario_names()) {
    const auto sc = make_scenario(name.c_str(), 0);
    EXPECT_TRUE(sc->events().empty()) << name;
    for (double t = 0; t < sc->duration_s(); t += 0.1) ASSERT_FALSE(sc->at(t).black) << name;
  }
}

}  // namespace
}  // namespace gazeflow
