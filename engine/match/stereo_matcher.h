// Multisize stereo correspondence (thesis §4.1.2): features of one image searched in the
// other along epipolar windows with the batched ZNCC kernel, a multisize decision
// (eq. 4.8-4.9, multisize_rule.h), and a left-right check that searches back from the match.
#pragma once
#include <functional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "engine/match/multisize_rule.h"
#include "kernels/ncc.h"

namespace gazeflow {

struct StereoMatchOptions {
  std::vector<int> sizes{25, 61, 91};  // concentric patch sizes (thesis: 25/61/91)
  float min_size_score = 0.5f;         // h_tc of eq. 4.9, applied to every size
  // Eq. 4.8-4.9 pick the argmax of the summed sizes. At depth edges and on slanted
  // surfaces the largest patch covers another surface and the sum locks onto it;
  // kConsistent also needs the sizes to peak together, else lets the smaller sizes decide
  // (multisize_rule.h; docs/model.md has the measurements). The thesis' rule stays the
  // default here; the pipeline picks kConsistent for model creation and extension
  // (TrackerOptions::stereo_rule, measured in docs/pipeline.md).
  MultisizeRule rule = MultisizeRule::kSummed;
  float agree_px = 1.0f;        // kConsistent: every size's peak this close to the match
  float fallback_score = 0.7f;  // kConsistent: h_tc when the larger sizes were dropped
  int min_fallback_sizes = 1;   // kConsistent: the fewest sizes a fallback decides on
  bool consistency_check = true;       // search back from the match into the source
  float consistency_tol_px = 1.0f;     // back-match must land this close (sub-pixel)
  float min_peak_ratio = 0.0f;         // optional ambiguity rejection (0 = off)
  bool subpixel = true;                // parabolic peak refinement (else integer argmax)
  MultisizeRuleOptions multisize() const;
  Status Check() const;
};

// kSizesDisagree: eq. 4.9 held on the summed peak, but the sizes peaked apart (kConsistent)
// and no fallback on the smaller sizes passed.
enum class MatchReject { kNone, kNoWindow, kLowScore, kAmbiguous, kInconsistent, kSizesDisagree };

struct StereoMatch {
  cv::Point2f src;  // the feature in the source image
  cv::Point2f dst;  // its sub-pixel match in the destination image
  float score = 0;  // r at the match (eq. 4.7) over the sizes that decided it
  std::array<float, kMaxNccSizes> size_scores{};  // every size's r_k at the match
  int sizes_used = 0;  // the smallest sizes that decided (fewer than all: a fallback)
  float peak_ratio = 0;
  MatchReject reject = MatchReject::kNoWindow;
  bool accepted() const { return reject == MatchReject::kNone; }
};

// Candidate-centre windows in the other image for a point (several short rectangles can
// cover a slanted epipolar band).
using WindowFn = std::function<std::vector<cv::Rect>(const cv::Point2f&)>;

// The affine map of point i's surface from the destination view to the source view (the
// inverse warp A of eq. 5.3, engine/track/patch_warp.h); false: match unwarped.
using PatchWarpFn = std::function<bool(size_t point, cv::Matx22d* A)>;

// Matches every point of `points` (in `src`) into `dst`. Two kernel batches: forward for
// all features, then backward for the candidates. Textures are added to the kernel's
// atlas and removed again before returning. With `warp`, each texture is warped into the
// other view before it is searched (§5.1.1 applied to stereo: on a slanted surface the two
// cameras see a patch foreshortened differently, which biases the peak), and the back-match
// texture by the inverse.
Status match_stereo(NccKernel& kernel, const cv::Mat& src, const cv::Mat& dst,
                    std::span<const cv::Point2f> points, const WindowFn& forward,
                    const WindowFn& backward, const StereoMatchOptions& options,
                    std::vector<StereoMatch>* matches, const PatchWarpFn& warp = {});

}  // namespace gazeflow
