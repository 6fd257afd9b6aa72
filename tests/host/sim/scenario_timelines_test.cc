// Scenario time lines: `talking` talks in spells at syllable rate, smiles and raises its
// brows after a neutral start, with driving's head motion; `pitch_wide` reaches +-45 pitch
// and the yaw-pitch corners; `sweep_repeat` sweeps three times with frontal holds; the
// expression scale; the older scenarios have no expressions at all; `drowsy` closes the eyes
// for long, nodding, over driving's head.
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
  for (double t = 0; t < sc->duration_s(); t += 0.05)
    ASSERT_DOUBLE_EQ(sc->at(t).head.yaw_deg, drive->at(t).head.yaw_deg) << t;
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
