// Which peak of a multisize ZNCC result is a stereo match (thesis §4.1.2, eq. 4.8-4.9), or
// why there is none; the rule is chosen per call, the kernel only reports the peaks.
#pragma once
#include <array>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "kernels/ncc.h"

namespace gazeflow {

enum class MultisizeRule {
  // Eq. 4.8-4.9 as printed: the argmax of the sum of every size, each size above h_tc.
  kSummed,
  // The same, and each size's own map peaks within agree_px of that argmax (the thesis'
  // Fig. 4.10: for a correct match "local maximums lay approximately at the same u"). When
  // the sizes disagree or a size fails h_tc - at a depth edge or on a slanted surface the
  // largest patch covers another surface and drags the sum onto it - the decision is
  // retried on the sum of the smaller sizes alone, with the stricter fallback_score.
  kConsistent,
};

struct MultisizeRuleOptions {
  MultisizeRule rule = MultisizeRule::kConsistent;
  float min_size_score = 0.5f;  // h_tc of eq. 4.9 on the decision that uses every size
  float agree_px = 1.0f;        // size peaks this close (sub-pixel) to the decided peak
  // h_tc on a decision that dropped the larger sizes: fewer sizes are weaker evidence, so
  // they must pass the thesis' tracking threshold (0.7, §5.1) instead of 0.5.
  float fallback_score = 0.7f;
  int min_fallback_sizes = 1;  // the fewest (smallest) sizes a fallback may decide on
  Status Check() const;
};

enum class MultisizeVerdict { kAccepted, kLowScore, kSizesDisagree };

struct MultisizeDecision {
  MultisizeVerdict verdict = MultisizeVerdict::kLowScore;
  int sizes_used = 0;            // how many of the smallest sizes decided
  cv::Point peak{-1, -1};        // integer peak of their sum
  cv::Point2f subpixel{-1, -1};  // its sub-pixel refinement
  float score = 0;               // their sum at the peak
  std::array<float, kMaxNccSizes> size_scores{};  // every size's r_k at the peak
  bool accepted() const { return verdict == MultisizeVerdict::kAccepted; }
};

// Decides on a valid kernel result. When nothing is accepted, the verdict says whether
// eq. 4.9 failed on every size's sum (kLowScore) or it held and the sizes disagreed.
MultisizeDecision decide_multisize(const NccResult& result, const MultisizeRuleOptions& options);

}  // namespace gazeflow
