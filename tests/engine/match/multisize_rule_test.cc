// The multisize decision rules on hand-made kernel results: eq. 4.8-4.9 as printed, the
// size agreement, the fallback to the smaller sizes and its stricter threshold.
#include <gtest/gtest.h>

#include "engine/match/multisize_rule.h"

namespace gazeflow {
namespace {

// A prefix peak at x (row 10) where every size scores `scores` and peaks at `size_x`.
NccPeak peak_at(float x, std::array<float, 3> scores, std::array<float, 3> size_x) {
  NccPeak p;
  p.peak = {cvRound(x), 10};
  p.subpixel = {x, 10};
  p.score = 0;
  for (int k = 0; k < 3; ++k) {
    p.size_scores[k] = scores[k];
    p.size_peaks[k] = {size_x[k], 10};
  }
  return p;
}

// Three sizes; prefix j peaks as given. The combined fields mirror prefix 2, as the kernel
// fills them.
NccResult result(const NccPeak& p1, const NccPeak& p2, const NccPeak& p3) {
  NccResult r;
  r.valid = true;
  r.n_sizes = 3;
  r.prefix_peaks = {p1, p2, p3, NccPeak{}};
  r.peak = p3.peak;
  r.subpixel = p3.subpixel;
  r.size_scores = p3.size_scores;
  return r;
}

MultisizeRuleOptions rule(MultisizeRule r) {
  MultisizeRuleOptions o;
  o.rule = r;
  return o;
}

TEST(MultisizeRule, AgreeingSizesDecideOnTheSumOfAll) {
  const NccPeak p = peak_at(50.2f, {0.8f, 0.7f, 0.6f}, {50.0f, 50.5f, 49.6f});
  const NccResult r = result(p, p, p);
  for (MultisizeRule k : {MultisizeRule::kSummed, MultisizeRule::kConsistent}) {
    const MultisizeDecision d = decide_multisize(r, rule(k));
    EXPECT_TRUE(d.accepted());
    EXPECT_EQ(d.sizes_used, 3);
    EXPECT_FLOAT_EQ(d.subpixel.x, 50.2f);
  }
}

TEST(MultisizeRule, SummedRuleIsEquationFourNine) {
  const NccPeak p = peak_at(50, {0.8f, 0.49f, 0.9f}, {50, 50, 50});
  const MultisizeDecision d = decide_multisize(result(p, p, p), rule(MultisizeRule::kSummed));
  EXPECT_FALSE(d.accepted());
  EXPECT_EQ(d.verdict, MultisizeVerdict::kLowScore);
  // The summed rule ignores where the sizes peak.
  const NccPeak apart = peak_at(50, {0.8f, 0.7f, 0.9f}, {50, 50, 40});
  EXPECT_TRUE(decide_multisize(result(apart, apart, apart), rule(MultisizeRule::kSummed)).accepted());
}

// The largest size peaks 6 px away (another surface behind a depth edge): the two smaller
// sizes agree on their own peak, which is taken.
TEST(MultisizeRule, LargestSizeAwayFallsBackToTheSmallerSizes) {
  const NccPeak all = peak_at(44, {0.6f, 0.65f, 0.9f}, {46.8f, 44.5f, 44.0f});
  const NccPeak two = peak_at(50.3f, {0.85f, 0.75f, 0.3f}, {50.1f, 50.6f, 47.0f});
  const NccPeak one = peak_at(50.1f, {0.86f, 0.7f, 0.3f}, {50.1f, 50.6f, 47.0f});
  const MultisizeDecision d = decide_multisize(result(one, two, all), rule(MultisizeRule::kConsistent));
  ASSERT_TRUE(d.accepted());
  EXPECT_EQ(d.sizes_used, 2);
  EXPECT_FLOAT_EQ(d.subpixel.x, 50.3f);
  EXPECT_FLOAT_EQ(d.size_scores[2], 0.3f);  // every size's score is reported
}

// A fallback must pass the stricter threshold on every size it uses; the smallest size
// alone may decide when allowed, and not when min_fallback_sizes forbids it.
TEST(MultisizeRule, FallbackNeedsTheStricterThreshold) {
  const NccPeak all = peak_at(44, {0.6f, 0.65f, 0.9f}, {46.8f, 44.5f, 44.0f});
  const NccPeak two = peak_at(50.3f, {0.85f, 0.65f, 0.3f}, {50.1f, 50.6f, 47.0f});
  const NccPeak one = peak_at(50.1f, {0.86f, 0.7f, 0.3f}, {50.1f, 50.6f, 47.0f});
  MultisizeRuleOptions o = rule(MultisizeRule::kConsistent);
  MultisizeDecision d = decide_multisize(result(one, two, all), o);  // 0.65 < 0.7 on two sizes
  ASSERT_TRUE(d.accepted());
  EXPECT_EQ(d.sizes_used, 1);
  EXPECT_FLOAT_EQ(d.subpixel.x, 50.1f);
  o.min_fallback_sizes = 2;
  d = decide_multisize(result(one, two, all), o);
  EXPECT_FALSE(d.accepted());
  // Eq. 4.9 held on the summed peak: the rejection says the sizes disagreed.
  EXPECT_EQ(d.verdict, MultisizeVerdict::kSizesDisagree);
  EXPECT_FLOAT_EQ(d.subpixel.x, 44.0f);
}

TEST(MultisizeRule, LowScoresEverywhereAreLowScore) {
  const NccPeak p = peak_at(50, {0.4f, 0.6f, 0.6f}, {50, 50, 50});
  const MultisizeDecision d = decide_multisize(result(p, p, p), rule(MultisizeRule::kConsistent));
  EXPECT_FALSE(d.accepted());
  EXPECT_EQ(d.verdict, MultisizeVerdict::kLowScore);
  EXPECT_FALSE(decide_multisize(NccResult{}, rule(MultisizeRule::kConsistent)).accepted());
}

// The agreement is a sub-pixel distance: just inside and just outside agree_px.
TEST(MultisizeRule, AgreementToleranceIsSubpixel) {
  MultisizeRuleOptions o = rule(MultisizeRule::kConsistent);
  o.min_fallback_sizes = 3;  // no fallback: only the agreement decides
  const NccPeak in = peak_at(50, {0.8f, 0.8f, 0.8f}, {50, 50.9f, 49.05f});
  EXPECT_TRUE(decide_multisize(result(in, in, in), o).accepted());
  const NccPeak out = peak_at(50, {0.8f, 0.8f, 0.8f}, {50, 51.1f, 50});
  EXPECT_FALSE(decide_multisize(result(out, out, out), o).accepted());
  o.agree_px = 1.5f;
  EXPECT_TRUE(decide_multisize(result(out, out, out), o).accepted());
}

TEST(MultisizeRule, OptionsAreChecked) {
  MultisizeRuleOptions o;
  EXPECT_TRUE(o.Check().ok());
  o.agree_px = -1;
  EXPECT_FALSE(o.Check().ok());
  o.agree_px = kNccSizePeakRadius;  // a size peak on its search border would "agree"
  EXPECT_FALSE(o.Check().ok());
  o.agree_px = 1;
  o.min_fallback_sizes = 0;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazeflow
