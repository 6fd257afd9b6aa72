// The multisize decision rules: eq. 4.8-4.9 as printed, and the size-consistent variant.
#include "engine/match/multisize_rule.h"

#include <cmath>
#include <string>

namespace gazeflow {

Status MultisizeRuleOptions::Check() const {
  // A size peak found on the border of its search square is not a maximum near the
  // decided peak; the tolerance must stay inside that square to tell the two apart.
  if (!(agree_px >= 0 && agree_px < kNccSizePeakRadius - 0.5f))
    return Status::Error("multisize agreement must be in [0, " +
                         std::to_string(kNccSizePeakRadius - 0.5f) + ") px");
  if (min_fallback_sizes < 1) return Status::Error("a multisize fallback needs >= 1 size");
  return Status::Ok();
}

namespace {

// Eq. 4.9 on the j smallest sizes at `p`, and (if `agree_px` >= 0) their peaks around p.
bool passes(const NccPeak& p, int j, float min_score, float agree_px) {
  for (int k = 0; k < j; ++k) {
    if (!(p.size_scores[k] > min_score)) return false;
    const cv::Point2f d = p.size_peaks[k] - p.subpixel;
    if (agree_px >= 0 && !(std::hypot(d.x, d.y) <= agree_px)) return false;
  }
  return true;
}

MultisizeDecision decided(const NccPeak& p, int j) {
  return {MultisizeVerdict::kAccepted, j, p.peak, p.subpixel, p.score, p.size_scores};
}

}  // namespace

MultisizeDecision decide_multisize(const NccResult& r, const MultisizeRuleOptions& o) {
  const int K = r.n_sizes;
  MultisizeDecision none;
  if (!r.valid || K < 1) return none;
  const NccPeak& all = r.prefix_peaks[K - 1];
  none.sizes_used = K;
  none.peak = all.peak;
  none.subpixel = all.subpixel;
  none.score = all.score;
  none.size_scores = all.size_scores;
  if (o.rule == MultisizeRule::kSummed)  // eq. 4.8-4.9
    return passes(all, K, o.min_size_score, -1) ? decided(all, K) : none;

  if (passes(all, K, o.min_size_score, o.agree_px)) return decided(all, K);
  if (passes(all, K, o.min_size_score, -1)) none.verdict = MultisizeVerdict::kSizesDisagree;
  for (int j = K - 1; j >= o.min_fallback_sizes; --j)
    if (passes(r.prefix_peaks[j - 1], j, o.fallback_score, o.agree_px))
      return decided(r.prefix_peaks[j - 1], j);
  return none;
}

}  // namespace gazeflow
