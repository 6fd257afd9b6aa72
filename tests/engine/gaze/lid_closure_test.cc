// Lid closure from seeded aperture distributions: nothing before min_samples, open and shut
// from the quantiles, no shut frames seen, the open aperture against eye pitch and its
// extrapolation, non-finite apertures, and the options' check.
#include "engine/gaze/lid_closure.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace gazeflow {
namespace {

// `n` apertures ~ N(mean, sd) at `pitch`.
void feed(LidClosure& c, std::mt19937& rng, int n, double mean, double sd, double pitch) {
  std::normal_distribution<double> d(mean, sd);
  for (int i = 0; i < n; ++i) c.add(d(rng), pitch);
}

// 2000 frames, 97 % open (1.7 +- 0.05 radii) and 3 % shut (0.3 +- 0.03), interleaved.
LidClosure open_and_blinks(double pitch = NAN) {
  LidClosure c;
  std::mt19937 rng(11);
  for (int k = 0; k < 20; ++k) {
    feed(c, rng, 97, 1.7, 0.05, pitch);
    feed(c, rng, 3, 0.3, 0.03, pitch);
  }
  return c;
}

TEST(LidClosure, NothingBeforeMinSamples) {
  LidClosure c;
  EXPECT_TRUE(std::isnan(c.closure(1.0, 0)));
  EXPECT_TRUE(std::isnan(c.open_aperture(0)));
  EXPECT_TRUE(std::isnan(c.shut_aperture()));
  const int n = LidClosureOptions().min_samples;
  for (int i = 0; i < n - 1; ++i) c.add(1.6 + 0.002 * i, 0);
  EXPECT_EQ(c.samples(), n - 1);
  EXPECT_TRUE(std::isnan(c.closure(1.0, 0)));
  EXPECT_TRUE(std::isnan(c.open_aperture(NAN)));
  c.add(1.6, 0);
  EXPECT_EQ(c.samples(), n);
  EXPECT_TRUE(std::isfinite(c.closure(1.0, 0)));
  EXPECT_TRUE(std::isfinite(c.open_aperture(0)));
}

TEST(LidClosure, OpenAndShutFromTheQuantiles) {
  const LidClosure c = open_and_blinks();
  EXPECT_EQ(c.samples(), 2000);
  EXPECT_NEAR(c.open_aperture(NAN), 1.76, 0.04);  // ~ the open frames' 0.9 quantile
  EXPECT_NEAR(c.shut_aperture(), 0.31, 0.04);     // inside the shut frames
  EXPECT_LT(c.closure(1.7, NAN), 0.15);
  EXPECT_GT(c.closure(0.3, NAN), 0.85);
  const double half = c.closure(1.0, NAN);
  EXPECT_GT(half, 0.3);
  EXPECT_LT(half, 0.7);
  EXPECT_EQ(c.closure(2.5, NAN), 0.0);  // wider than open: clamped
  EXPECT_EQ(c.closure(0.0, NAN), 1.0);  // narrower than shut: clamped
  double last = 1.0;
  for (double a = 0; a <= 2.0 + 1e-9; a += 0.05) {
    const double v = c.closure(a, NAN);
    ASSERT_TRUE(v >= 0 && v <= 1) << a;
    EXPECT_LE(v, last + 1e-12) << a;
    last = v;
  }
}

TEST(LidClosure, SamePitchEverywhereIsTheOverallQuantile) {
  // All frames in one pitch bin: no line (fewer than two bins), the overall quantile.
  const LidClosure c = open_and_blinks(3.0);
  EXPECT_DOUBLE_EQ(c.open_aperture(3.0), c.open_aperture(NAN));
  EXPECT_DOUBLE_EQ(c.open_aperture(-25.0), c.open_aperture(NAN));
  EXPECT_LT(c.closure(1.7, 3.0), 0.15);
  EXPECT_GT(c.closure(0.3, 3.0), 0.85);
}

TEST(LidClosure, NoShutFramesSeenMeansAShutApertureOfZero) {
  LidClosure c;
  std::mt19937 rng(5);
  feed(c, rng, 500, 1.7, 0.05, NAN);
  EXPECT_EQ(c.shut_aperture(), 0.0);
  EXPECT_EQ(c.closure(0.0, NAN), 1.0);
  const double open = c.open_aperture(NAN);
  EXPECT_NEAR(c.closure(0.5 * open, NAN), 0.5, 0.02);
  // A droop that stays above max_shut_share of the open aperture is no closure seen either.
  feed(c, rng, 20, 1.0, 0.02, NAN);  // 3.8 % of the frames
  EXPECT_EQ(c.shut_aperture(), 0.0);
}

// Open apertures narrowing as the eye looks down: 1.7 at -10 deg, 1.2 at +15 deg, and blinks.
LidClosure by_pitch(const LidClosureOptions& o = {}) {
  LidClosure c(o);
  std::mt19937 rng(21);
  for (int k = 0; k < 5; ++k) {
    feed(c, rng, 40, 1.7, 0.03, -10);
    feed(c, rng, 40, 1.2, 0.03, 15);
    feed(c, rng, 3, 0.3, 0.03, NAN);
  }
  return c;
}

TEST(LidClosure, OpenApertureFollowsEyePitch) {
  const LidClosure c = by_pitch();
  EXPECT_NEAR(c.open_aperture(15), 1.24, 0.05);
  EXPECT_NEAR(c.open_aperture(-10), 1.76, 0.06);
  EXPECT_GT(c.open_aperture(0), c.open_aperture(15));
  EXPECT_LT(c.open_aperture(0), c.open_aperture(-10));
  // Looking down the narrower aperture is open; looking up it is a partial closure.
  EXPECT_LT(c.closure(1.2, 15), 0.2);
  EXPECT_GT(c.closure(1.2, -10), 0.3);
  EXPECT_GT(c.closure(0.3, 15), 0.85);
  EXPECT_GT(c.closure(0.3, -10), 0.85);
}

TEST(LidClosure, BinsWithTooFewSamplesAreNotInTheLine) {
  LidClosure c;
  std::mt19937 rng(8);
  feed(c, rng, 100, 1.7, 0.03, -10);
  feed(c, rng, LidClosureOptions().min_bin_samples - 1, 1.2, 0.03, 15);
  EXPECT_DOUBLE_EQ(c.open_aperture(15), c.open_aperture(NAN));
  feed(c, rng, 1, 1.2, 0.03, 15);  // now min_bin_samples there
  EXPECT_LT(c.open_aperture(15), c.open_aperture(NAN) - 0.1);
}

TEST(LidClosure, ExtrapolationIsLimitedToExtrapolateBins) {
  LidClosureOptions o;
  o.extrapolate_bins = 1;  // the bins seen are centred at -9 and 15 deg: the line to -15..21
  const LidClosure c = by_pitch(o);
  const double at_edge = c.open_aperture(21);
  EXPECT_LT(at_edge, c.open_aperture(15) - 0.08);  // beyond the bins seen, on the line
  EXPECT_DOUBLE_EQ(c.open_aperture(28), at_edge);   // no further
  EXPECT_DOUBLE_EQ(c.open_aperture(90), at_edge);   // also outside the pitch range
  EXPECT_GT(c.open_aperture(-15), c.open_aperture(-9) + 0.08);
  EXPECT_DOUBLE_EQ(c.open_aperture(-29), c.open_aperture(-15));

  o.extrapolate_bins = 0;
  const LidClosure none = by_pitch(o);
  EXPECT_DOUBLE_EQ(none.open_aperture(25), none.open_aperture(15));
  EXPECT_DOUBLE_EQ(none.open_aperture(-25), none.open_aperture(-9));
  EXPECT_LT(none.open_aperture(12), none.open_aperture(-6));
}

TEST(LidClosure, NonFiniteAperturesAreIgnored) {
  LidClosure c = open_and_blinks(0);
  const double open = c.open_aperture(0), shut = c.shut_aperture(), mid = c.closure(1.0, 0);
  for (int i = 0; i < 500; ++i) {
    c.add(NAN, 0);
    c.add(INFINITY, 0);
    c.add(-INFINITY, 0);
  }
  EXPECT_EQ(c.samples(), 2000);
  EXPECT_EQ(c.open_aperture(0), open);
  EXPECT_EQ(c.shut_aperture(), shut);
  EXPECT_EQ(c.closure(1.0, 0), mid);
  EXPECT_TRUE(std::isnan(c.closure(NAN, 0)));
  // An unknown pitch still counts overall.
  c.add(1.7, NAN);
  EXPECT_EQ(c.samples(), 2001);
}

TEST(LidClosure, CheckRejectsBadOptions) {
  EXPECT_TRUE(LidClosureOptions().Check().ok());
  auto bad = [](auto set) {
    LidClosureOptions o;
    set(o);
    return !o.Check().ok();
  };
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.open_quantile = 0; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.open_quantile = 1; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.open_quantile = NAN; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.shut_quantile = -0.01; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.shut_quantile = 0.9; }));  // == open
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.shut_quantile = NAN; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.max_shut_share = 1; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.max_shut_share = -0.1; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.min_samples = 0; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.min_bin_samples = 0; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.extrapolate_bins = -1; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.extrapolate_bins = NAN; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.bin_deg = 0; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.max_pitch_deg = -5; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.max_aperture = 0; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.resolution = 0; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.resolution = NAN; }));
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.resolution = 1e-6; }));  // 3e6 cells
  EXPECT_TRUE(bad([](LidClosureOptions& o) { o.bin_deg = 1e-3; }));     // 6e4 bins
  // Good non-defaults pass.
  EXPECT_FALSE(bad([](LidClosureOptions& o) { o.shut_quantile = 0; o.max_shut_share = 0; }));
  EXPECT_FALSE(bad([](LidClosureOptions& o) { o.extrapolate_bins = 0; o.min_samples = 1; }));
}

}  // namespace
}  // namespace gazeflow
