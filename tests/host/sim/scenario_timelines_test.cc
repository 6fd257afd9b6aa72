// Scenario time lines: `talking` talks in spells at syllable rate, smiles and raises its
// brows after a neutral start, with driving's head motion; `pitch_wide` reaches +-45 pitch
// and the yaw-pitch corners; `sweep_repeat` sweeps three times with frontal holds; the
// expression scale; the older scenarios have no expressions at all; `drowsy` closes the eyes
// for long, nodding, over driving's head, stares unresponsive between the first two closures
// and its lids droop over the session.
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "host/io/zones_yaml.h"
#include "host/sim/head_model.h"
#include "host/sim/scenario.h"

namespace gazeflow {
namespace {

std::unique_ptr<Scenario> make(const char* name, double expressions = 1, uint32_t seed = 1) {
  SimOptions o;
  o.scenario = name;
  o.seed = seed;
  o.expressions = expressions;
  std::unique_ptr<Scenario> sc;
  const auto head = HeadModel::shared("procedural", nullptr);
  EXPECT_TRUE(Scenario::Create(o, default_cabin_zones(), head->gaze_origin(), &sc).ok()) << name;
  return sc;
}

// Closed intervals [t0, t1] where value(t) > threshold, sampled every dt, joining intervals
// separated by less than `join` seconds.
std::vector<std::pair<double, double>> intervals_above(const std::function<double(double)>& value,
                                                       double from, double to, double threshold,
                                                       double join, double dt = 0.005) {
  std::vector<std::pair<double, double>> out;
  for (double t = from; t <= to; t += dt) {
    if (value(t) <= threshold) continue;
    if (!out.empty() && t - out.back().second < join)
      out.back().second = t;
    else
      out.push_back({t, t});
  }
  return out;
}

TEST(SimTalking, NeutralAtTheStartThenTalkingSpellsAtSyllableRate) {
  const auto sc = make("talking");
  ASSERT_DOUBLE_EQ(sc->duration_s(), 30);
  for (double t = 0; t <= 1.2; t += 0.01) {
    const SceneState s = sc->at(t);
    EXPECT_TRUE(s.expression.neutral()) << t;
    EXPECT_EQ(s.head.yaw_deg, 0) << t;
    EXPECT_EQ(s.head.pitch_deg, 0) << t;
  }
  // A good part of the call the mouth is open beyond 0.2.
  int open = 0, n = 0;
  double peak = 0;
  for (double t = 2; t < sc->duration_s(); t += 0.005, ++n) {
    const double j = sc->at(t).expression.jaw_open;
    open += j > 0.2;
    peak = std::max(peak, j);
  }
  const double fraction = static_cast<double>(open) / n;
  std::printf("jaw_open > 0.2 for %.0f %% of the time after 2 s, peak %.2f\n", 100 * fraction,
              peak);
  EXPECT_GT(fraction, 0.2);
  EXPECT_LE(peak, 0.8);
  EXPECT_GT(peak, 0.6);

  // Spells: the jaw moves with pauses of half a second or more between them.
  auto jaw = [&](double t) { return sc->at(t).expression.jaw_open; };
  const auto spells = intervals_above(jaw, 0, sc->duration_s(), 0.1, 0.5);
  EXPECT_GE(spells.size(), 4u);
  // Syllables: a jaw opening above 0.15 per syllable, 3-6 a second within the spells (the
  // gaps between words lower it a little).
  int syllables = 0;
  double talking = 0;
  for (const auto& [t0, t1] : spells) {
    if (t1 - t0 < 1.0) continue;
    talking += t1 - t0;
    for (double t = t0; t <= t1; t += 0.005)
      syllables += jaw(t) > 0.15 && jaw(t) > jaw(t - 0.005) && jaw(t) >= jaw(t + 0.005);
  }
  ASSERT_GT(talking, 8);
  const double rate = syllables / talking;
  std::printf("%zu spells, %.1f s talking, %.2f syllables/s\n", spells.size(), talking, rate);
  EXPECT_GT(rate, 2.5);
  EXPECT_LT(rate, 6.5);
}

TEST(SimTalking, SmilesAndBrowRaisesLastHalfASecondToTwoSeconds) {
  const auto sc = make("talking");
  for (const bool smile : {true, false}) {
    auto v = [&](double t) {
      const Expression e = sc->at(t).expression;
      return smile ? e.smile : e.brow_raise;
    };
    const auto events = intervals_above(v, 0, sc->duration_s(), 0.01, 0.05);
    EXPECT_GE(events.size(), 2u) << (smile ? "smiles" : "brow raises");
    for (const auto& [t0, t1] : events) {
      EXPECT_GT(t1 - t0, 0.3) << t0;  // the low ends of the onset and release are cut off
      EXPECT_LE(t1 - t0, 2.0) << t0;
      double peak = 0;
      for (double t = t0; t <= t1; t += 0.005) peak = std::max(peak, v(t));
      EXPECT_GE(peak, 0.4) << t0;
      EXPECT_LE(peak, 1.0) << t0;
    }
  }
}

TEST(SimTalking, MovesTheHeadEyesAndLightExactlyAsDrivingDoes) {
  const auto talk = make("talking"), drive = make("driving");
  bool any_expression = false;
  for (double t = 0; t < 30; t += 0.05) {
    const SceneState a = talk->at(t), b = drive->at(t);
    ASSERT_EQ(a.head.yaw_deg, b.head.yaw_deg) << t;
    ASSERT_EQ(a.head.pitch_deg, b.head.pitch_deg) << t;
    ASSERT_EQ(a.head.roll_deg, b.head.roll_deg) << t;
    ASSERT_EQ(a.head_t, b.head_t) << t;
    ASSERT_EQ(a.eye_yaw_deg, b.eye_yaw_deg) << t;
    ASSERT_EQ(a.eye_open, b.eye_open) << t;
    ASSERT_EQ(a.hand, b.hand) << t;
    ASSERT_EQ(a.sun_gain, b.sun_gain) << t;
    ASSERT_TRUE(b.expression.neutral()) << t;
    any_expression |= !a.expression.neutral();
  }
  EXPECT_TRUE(any_expression);
}

TEST(SimTalking, ExpressionScaleMultipliesTheAmplitudesAndZeroTurnsThemOff) {
  const auto one = make("talking", 1), two = make("talking", 2), off = make("talking", 0);
  int nonzero = 0;
  for (double t = 0; t < 30; t += 0.01) {
    const Expression a = one->at(t).expression, b = two->at(t).expression;
    EXPECT_DOUBLE_EQ(b.jaw_open, 2 * a.jaw_open) << t;
    EXPECT_DOUBLE_EQ(b.smile, 2 * a.smile) << t;
    EXPECT_DOUBLE_EQ(b.brow_raise, 2 * a.brow_raise) << t;
    EXPECT_TRUE(off->at(t).expression.neutral()) << t;
    EXPECT_EQ(off->at(t).head.yaw_deg, one->at(t).head.yaw_deg) << t;  // only the face differs
    nonzero += !a.neutral();
  }
  EXPECT_GT(nonzero, 1000);
  SimOptions bad;
  bad.expressions = 2.5;
  EXPECT_FALSE(bad.Check().ok());
  bad.expressions = -0.1;
  EXPECT_FALSE(bad.Check().ok());
}

TEST(SimScenarios, OnlyTalkingHasExpressionsEvenAtTheLargestScale) {
  for (const auto& name : sim_scenario_names()) {
    if (name == "talking") continue;
    const auto sc = make(name.c_str(), 2);
    for (double t = 0; t < sc->duration_s(); t += 0.02)
      ASSERT_TRUE(sc->at(t).expression.neutral()) << name << " at " << t;
  }
}

TEST(SimPitchWide, PitchesFortyFiveDownThenUpThenTheFourYawPitchCorners) {
  const auto sc = make("pitch_wide");
  ASSERT_DOUBLE_EQ(sc->duration_s(), 15);
  double max_p = -1e9, min_p = 1e9, t_max = 0, t_min = 0;
  bool corner[2][2] = {{false, false}, {false, false}};  // [yaw > 0][pitch > 0]
  for (double t = 0; t < sc->duration_s(); t += 0.01) {
    const YawPitchRoll h = sc->at(t).head;
    if (t <= 1.2) {
      EXPECT_EQ(h.yaw_deg, 0);
      EXPECT_EQ(h.pitch_deg, 0);
    }
    if (h.pitch_deg > max_p) max_p = h.pitch_deg, t_max = t;
    if (h.pitch_deg < min_p) min_p = h.pitch_deg, t_min = t;
    if (std::abs(h.yaw_deg) >= 59 && std::abs(h.pitch_deg) >= 29)
      corner[h.yaw_deg > 0][h.pitch_deg > 0] = true;
    EXPECT_LT(std::abs(h.roll_deg), 3) << t;  // small sway only
  }
  std::printf("pitch %.1f .. %.1f\n", min_p, max_p);
  EXPECT_GE(max_p, 44);     // down (docs/formats.md: positive pitch moves the nose towards +y)
  EXPECT_LE(min_p, -44);    // up
  EXPECT_LT(t_max, t_min);  // down first, as pitch_roll does
  for (int y = 0; y < 2; ++y)
    for (int p = 0; p < 2; ++p)
      EXPECT_TRUE(corner[y][p]) << "yaw " << (y ? "+" : "-") << " pitch " << (p ? "+" : "-");
  const YawPitchRoll end = sc->at(sc->duration_s() - 0.05).head;
  EXPECT_LT(std::abs(end.yaw_deg), 1.5);
  EXPECT_LT(std::abs(end.pitch_deg), 1.5);
}

TEST(SimDrowsy, ThreeLongClosuresTwoWithNodsOverDrivingsHead) {
  const auto sc = make("drowsy");
  const auto drive = make("driving");
  ASSERT_DOUBLE_EQ(sc->duration_s(), 30);
  // Closures: runs with the eyes nearly shut (< 0.1), joined across 0.1 s.
  const auto shut = intervals_above([&](double t) { return 1 - sc->at(t).eye_open; }, 0,
                                    sc->duration_s(), 0.9, 0.1);
  std::vector<std::pair<double, double>> long_ones;
  for (const auto& iv : shut)
    if (iv.second - iv.first >= 1.0) long_ones.push_back(iv);
  ASSERT_EQ(long_ones.size(), 3u);
  EXPECT_NEAR(long_ones[0].second - long_ones[0].first, 1.4, 0.35);
  EXPECT_NEAR(long_ones[1].second - long_ones[1].first, 2.2, 0.35);
  EXPECT_NEAR(long_ones[2].second - long_ones[2].first, 3.4, 0.35);
  // The head sinks during the two longer ones (the nod is added to driving's pitch) and is
  // back within half a second of the eyes opening; yaw is driving's throughout.
  for (int k = 1; k < 3; ++k) {
    const double end = long_ones[k].second;
    double nod = 0;
    for (double t = long_ones[k].first; t <= end; t += 0.01)
      nod = std::max(nod, sc->at(t).head.pitch_deg - drive->at(t).head.pitch_deg);
    EXPECT_GT(nod, 10) << k;
    EXPECT_NEAR(sc->at(end + 0.5).head.pitch_deg, drive->at(end + 0.5).head.pitch_deg, 0.5) << k;
  }
  // Yaw is driving's but for the unresponsive stare and its ramps (tested below).
  const Scenario::Stare st = sc->stare();
  ASSERT_TRUE(st.active());
  for (double t = 0; t < sc->duration_s(); t += 0.05) {
    if (t >= st.t0 - st.ramp_in && t <= st.t1 + st.ramp_out) continue;
    ASSERT_DOUBLE_EQ(sc->at(t).head.yaw_deg, drive->at(t).head.yaw_deg) << t;
  }
}

// Runs where the whole pose (head rotation and position, eye angles) stays exactly the same
// from one sample (every 10 ms) to the next, at least `min_s` long.
std::vector<std::pair<double, double>> frozen_runs(const Scenario& sc, double min_s) {
  std::vector<std::pair<double, double>> out;
  auto same = [](const SceneState& a, const SceneState& b) {
    return a.head.yaw_deg == b.head.yaw_deg && a.head.pitch_deg == b.head.pitch_deg &&
           a.head.roll_deg == b.head.roll_deg && a.head_t == b.head_t &&
           a.eye_yaw_deg == b.eye_yaw_deg && a.eye_pitch_deg == b.eye_pitch_deg;
  };
  double start = 0;
  SceneState prev = sc.at(0);
  for (double t = 0.01; t <= sc.duration_s() + 1e-9; t += 0.01) {
    const SceneState s = sc.at(t);
    if (!same(s, prev)) {
      if (t - 0.01 - start >= min_s) out.push_back({start, t - 0.01});
      start = t;
    }
    prev = s;
  }
  if (sc.duration_s() - start >= min_s) out.push_back({start, sc.duration_s()});
  return out;
}

TEST(SimDrowsy, UnresponsiveStareBetweenTheFirstTwoClosures) {
  // Seed 1: the stare is 4-5 s long, centred near 42 % of the span (pushed towards the middle
  // of the gap between the first and second closures); the whole pose is frozen (the first
  // 1.2 s are frontal and still too).
  const auto sc = make("drowsy");
  const auto drive = make("driving");
  const auto runs = frozen_runs(*sc, 1.0);
  for (const Closure& c : sc->closures())
    std::printf("closure %.2f .. %.2f s (shut %.2f s, nod %.1f deg)\n", c.t0, c.end(), c.hold, c.nod_deg);
  for (const auto& r : runs) std::printf("still %.2f .. %.2f s\n", r.first, r.second);
  ASSERT_EQ(runs.size(), 2u);  // the frontal start, then the stare
  EXPECT_LT(runs[0].first, 0.01);
  const auto [t0, t1] = runs[1];
  std::printf("stare %.2f .. %.2f s (%.2f s)\n", t0, t1, t1 - t0);
  EXPECT_GE(t1 - t0, 3.95);
  EXPECT_LE(t1 - t0, 5.05);
  EXPECT_NEAR(0.5 * (t0 + t1), 1.2 + 0.42 * 28.8, 1.5);
  const Scenario::Stare st = sc->stare();
  EXPECT_NEAR(st.t0, t0, 0.011);
  EXPECT_NEAR(st.t1, t1, 0.011);
  // Clear of the long closures, with the eyes open and unblinking, no hand over the face.
  ASSERT_EQ(sc->closures().size(), 3u);
  EXPECT_GT(t0 - st.ramp_in, sc->closures()[0].end() + 0.25);
  EXPECT_LT(t1 + st.ramp_out, sc->closures()[1].t0 - 0.25);
  for (double t = t0 - st.ramp_in; t <= t1 + st.ramp_out; t += 0.01) {
    const SceneState s = sc->at(t);
    ASSERT_GT(s.eye_open, 0.75) << t;
    ASSERT_LT(s.eye_open, 0.95) << t;  // the lids have drooped by then
    ASSERT_FALSE(s.hand) << t;
  }
  // Before the stare the driver moved (driving's glances); after it, the driver recovers:
  // driving's motion again once the ramp is over (until the next closure nods the head), and
  // continuous through the ramps.
  double moved = 0;
  for (double t = t0 - 3; t < t0 - st.ramp_in; t += 0.01)
    moved = std::max(moved, std::abs(sc->at(t).head.yaw_deg - sc->at(t0).head.yaw_deg));
  EXPECT_GT(moved, 0.3);
  ASSERT_GT(sc->closures()[1].t0 - (t1 + st.ramp_out), 0.25);
  for (double t = t1 + st.ramp_out + 0.01; t < sc->closures()[1].t0; t += 0.01) {
    ASSERT_EQ(sc->at(t).head.yaw_deg, drive->at(t).head.yaw_deg) << t;
    ASSERT_EQ(sc->at(t).eye_yaw_deg, drive->at(t).eye_yaw_deg) << t;
  }
  for (double t = t0 - st.ramp_in - 0.1; t < t1 + st.ramp_out + 0.1; t += 0.002) {
    const SceneState a = sc->at(t), b = sc->at(t + 0.002);
    ASSERT_LT(std::abs(a.head.yaw_deg - b.head.yaw_deg), 0.5) << t;
    ASSERT_LT(std::abs(a.eye_yaw_deg - b.eye_yaw_deg), 1.0) << t;
  }
  // driving's hand pass (seed 1: over the stare) comes after it, clear of the closures too.
  double hand_from = -1;
  for (double t = 0; t < sc->duration_s(); t += 0.01) {
    if (!sc->at(t).hand) continue;
    if (hand_from < 0) hand_from = t;
    for (const Closure& c : sc->closures()) ASSERT_FALSE(t >= c.t0 && t <= c.end()) << t;
  }
  bool drive_hand = false;  // driving's pass is near the stare, drowsy's after it
  for (double t = t0 - st.ramp_in - 0.3; t <= t1 + st.ramp_out + 0.3; t += 0.01)
    drive_hand |= drive->at(t).hand;
  EXPECT_TRUE(drive_hand);
  EXPECT_GT(hand_from, t1 + st.ramp_out);
  // Other seeds have a stare of at least 2 s, clear of the closures, or none at all.
  for (uint32_t seed = 2; seed <= 12; ++seed) {
    const auto o = make("drowsy", 1, seed);
    const Scenario::Stare s = o->stare();
    if (!s.active()) continue;
    EXPECT_GE(s.t1 - s.t0, 2.0) << seed;
    for (const Closure& c : o->closures())
      EXPECT_TRUE(s.t1 + s.ramp_out < c.t0 || s.t0 - s.ramp_in > c.end()) << seed;
  }
  // Only drowsy stares.
  for (const auto& name : sim_scenario_names())
    if (name != "drowsy") EXPECT_FALSE(make(name.c_str())->stare().active()) << name;
}

TEST(SimDrowsy, LidsDroopOverTheSessionOpenFramesStayBelowHalfClosed) {
  const auto sc = make("drowsy");
  auto open_level = [&](double from, double to) {  // the widest opening in [from, to]
    double m = 0;
    for (double t = from; t <= to; t += 0.01) m = std::max(m, sc->at(t).eye_open);
    return m;
  };
  EXPECT_GE(open_level(1.2, 3.2), 0.99);
  const double end = open_level(sc->duration_s() - 0.8, sc->duration_s());
  std::printf("open level at the end %.3f\n", end);
  EXPECT_GT(end, 0.75);
  EXPECT_LT(end, 0.85);
  // Halfway the lid has sunk about half as much (a smooth step).
  EXPECT_NEAR(open_level(14.5, 16.0), 1 - (1 - end) / 2, 0.05);
  // Every frame more than half closed is part of a blink or a closure: within 0.8 s (the
  // slowest blink) of the lids meeting.
  const double dt = 1.0 / 30;
  std::vector<double> open;
  for (double t = 0; t < sc->duration_s(); t += dt) open.push_back(sc->at(t).eye_open);
  const int reach = static_cast<int>(0.8 / dt);
  for (size_t i = 0; i < open.size(); ++i) {
    if (open[i] >= 0.5) continue;
    bool shut = false;
    for (int k = -reach; k <= reach && !shut; ++k) {
      const long j = static_cast<long>(i) + k;
      shut = j >= 0 && j < static_cast<long>(open.size()) && open[j] < 0.05;
    }
    EXPECT_TRUE(shut) << "eye_open " << open[i] << " at " << i * dt << " s";
  }
  // driving's lids do not droop.
  const auto drive = make("driving");
  double drive_end = 0;
  for (double t = 29.2; t <= 30; t += 0.01) drive_end = std::max(drive_end, drive->at(t).eye_open);
  EXPECT_EQ(drive_end, 1.0);
}

TEST(SimSweepRepeat, ThreeFullYawSweepsWithFrontalHoldsBetween) {
  const auto sc = make("sweep_repeat");
  ASSERT_DOUBLE_EQ(sc->duration_s(), 30);
  // The sequence of states: + (yaw >= 89), - (yaw <= -89), F (|yaw| < 1 for a second or more).
  std::string seq;
  double frontal_since = 0;
  for (double t = 0; t < sc->duration_s(); t += 0.01) {
    const double yaw = sc->at(t).head.yaw_deg;
    if (std::abs(yaw) >= 1) frontal_since = t;
    char c = 0;
    if (yaw >= 89)
      c = '+';
    else if (yaw <= -89)
      c = '-';
    else if (t - frontal_since >= 1.0)
      c = 'F';
    if (c && (seq.empty() || seq.back() != c)) seq += c;
  }
  EXPECT_EQ(seq, "F+-F+-F+-F");
}

}  // namespace
}  // namespace gazeflow
