// Multisize stereo correspondence (thesis §4.1.2): features of one image searched in the
// other along epipolar windows with the batched ZNCC kernel, every size above h_tc
// (eq. 4.9), and a left-right consistency check that searches back from the match.
#pragma once
#include <functional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "kernels/ncc.h"

namespace gazeflow {

struct StereoMatchOptions {
  std::vector<int> sizes{25, 61, 91};  // concentric patch sizes (thesis: 25/61/91)
  float min_size_score = 0.5f;         // h_tc of eq. 4.9, applied to every size
  bool consistency_check = true;       // search back from the match into the source
  float consistency_tol_px = 1.0f;     // back-match must land this close (sub-pixel)
  float min_peak_ratio = 0.0f;         // optional ambiguity rejection (0 = off)
  bool subpixel = true;                // parabolic peak refinement (else integer argmax)
  Status Check() const;
};

enum class MatchReject { kNone, kNoWindow, kLowScore, kAmbiguous, kInconsistent };

struct StereoMatch {
  cv::Point2f src;  // the feature in the source image
  cv::Point2f dst;  // its sub-pixel match in the destination image
  float score = 0;  // combined r at the match (eq. 4.7)
  std::array<float, kMaxNccSizes> size_scores{};
  float peak_ratio = 0;
  MatchReject reject = MatchReject::kNoWindow;
  bool accepted() const { return reject == MatchReject::kNone; }
};

// Candidate-centre windows in the other image for a point (several short rectangles can
// cover a slanted epipolar band).
using WindowFn = std::function<std::vector<cv::Rect>(const cv::Point2f&)>;

// Matches every point of `points` (in `src`) into `dst`. Two kernel batches: forward for
// all features, then backward for the candidates. Textures are added to the kernel's
// atlas and removed again before returning.
Status match_stereo(NccKernel& kernel, const cv::Mat& src, const cv::Mat& dst,
                    std::span<const cv::Point2f> points, const WindowFn& forward,
                    const WindowFn& backward, const StereoMatchOptions& options,
                    std::vector<StereoMatch>* matches);

}  // namespace gazeflow
