// Batched multisize stereo matching with a consistency check.
#include "engine/match/stereo_matcher.h"

#include <cmath>
#include <string>

#include "engine/track/patch_warp.h"

namespace gazeflow {

MultisizeRuleOptions StereoMatchOptions::multisize() const {
  return {rule, min_size_score, agree_px, fallback_score, min_fallback_sizes};
}

Status StereoMatchOptions::Check() const {
  if (sizes.empty() || static_cast<int>(sizes.size()) > kMaxNccSizes)
    return Status::Error("stereo matching needs 1.." + std::to_string(kMaxNccSizes) +
                         " patch sizes");
  if (consistency_tol_px < 0) return Status::Error("consistency tolerance must be >= 0");
  return multisize().Check();
}

namespace {

// A texture of the largest size centred on a (rounded) point, or empty near the border.
cv::Mat cut_patch(const cv::Mat& img, const cv::Point2f& p, int side) {
  const int h = side / 2;
  const cv::Point c(cvRound(p.x), cvRound(p.y));
  const cv::Rect r(c.x - h, c.y - h, side, side);
  if ((r & cv::Rect(0, 0, img.cols, img.rows)) != r) return {};
  return img(r).clone();
}

struct Search {
  int feature;
  int texture;
  std::vector<cv::Rect> windows;
};

// Runs one batch: every search's windows against `image`; per search the best valid
// window result (highest combined score).
Status run_searches(NccKernel& k, const cv::Mat& image, const std::vector<Search>& searches,
                    std::vector<NccResult>* best) {
  std::vector<NccJob> jobs;
  std::vector<int> owner;
  for (size_t i = 0; i < searches.size(); ++i)
    for (const cv::Rect& w : searches[i].windows) {
      jobs.push_back({0, searches[i].texture, w});
      owner.push_back(static_cast<int>(i));
    }
  std::vector<NccResult> results(jobs.size());
  if (Status s = k.run(std::span<const cv::Mat>(&image, 1), jobs, results); !s.ok()) return s;
  best->assign(searches.size(), NccResult{});
  for (size_t j = 0; j < jobs.size(); ++j) {
    NccResult& b = (*best)[owner[j]];
    if (results[j].valid && (!b.valid || results[j].score > b.score)) b = results[j];
  }
  return Status::Ok();
}

}  // namespace

Status match_stereo(NccKernel& kernel, const cv::Mat& src, const cv::Mat& dst,
                    std::span<const cv::Point2f> points, const WindowFn& forward,
                    const WindowFn& backward, const StereoMatchOptions& o,
                    std::vector<StereoMatch>* matches, const PatchWarpFn& warp) {
  if (Status s = o.Check(); !s.ok()) return s;
  const MultisizeRuleOptions rule = o.multisize();
  const int side = o.sizes.back();
  matches->assign(points.size(), StereoMatch{});
  std::vector<int> textures;
  auto release = [&] {
    for (int id : textures) kernel.remove_texture(id);
  };

  std::vector<Search> fwd;
  std::vector<cv::Matx22d> warps;  // per forward search; identity when unwarped
  for (size_t i = 0; i < points.size(); ++i) {
    (*matches)[i].src = points[i];
    cv::Mat patch = cut_patch(src, points[i], side);
    if (patch.empty()) continue;
    cv::Matx22d A = cv::Matx22d::eye();
    if (warp && warp(i, &A) && cv::determinant(A) > 1e-3) {
      cv::Mat warped;
      warp_texture(patch, A, &warped);
      patch = warped;
    } else {
      A = cv::Matx22d::eye();
    }
    warps.push_back(A);
    int id;
    if (Status s = kernel.add_texture({patch, o.sizes}, &id); !s.ok()) {
      release();
      return s;
    }
    textures.push_back(id);
    fwd.push_back({static_cast<int>(i), id, forward(points[i])});
  }
  std::vector<NccResult> fres;
  if (Status s = run_searches(kernel, dst, fwd, &fres); !s.ok()) {
    release();
    return s;
  }

  std::vector<Search> back;
  for (size_t i = 0; i < fwd.size(); ++i) {
    StereoMatch& m = (*matches)[fwd[i].feature];
    const NccResult& r = fres[i];
    if (!r.valid) continue;
    const MultisizeDecision d = decide_multisize(r, rule);
    // The texture was cut at the rounded feature: carry its fractional part over.
    const cv::Point2f peak = o.subpixel ? d.subpixel : cv::Point2f(d.peak);
    m.dst = peak + cv::Point2f(m.src.x - cvRound(m.src.x), m.src.y - cvRound(m.src.y));
    m.score = d.score;
    m.size_scores = d.size_scores;
    m.sizes_used = d.sizes_used;
    m.peak_ratio = r.peak_ratio;
    m.reject = d.accepted()                                         ? MatchReject::kNone
               : d.verdict == MultisizeVerdict::kSizesDisagree ? MatchReject::kSizesDisagree
                                                               : MatchReject::kLowScore;
    if (m.accepted() && o.min_peak_ratio > 0 && r.peak_ratio < o.min_peak_ratio)
      m.reject = MatchReject::kAmbiguous;
    if (!m.accepted() || !o.consistency_check) continue;
    cv::Mat patch = cut_patch(dst, m.dst, side);
    if (patch.empty()) {
      m.reject = MatchReject::kInconsistent;
      continue;
    }
    if (warps[i] != cv::Matx22d::eye()) {
      cv::Mat warped;
      warp_texture(patch, warps[i].inv(), &warped);
      patch = warped;
    }
    int id;
    if (Status s = kernel.add_texture({patch, o.sizes}, &id); !s.ok()) {
      release();
      return s;
    }
    textures.push_back(id);
    back.push_back({fwd[i].feature, id, backward(m.dst)});
  }
  std::vector<NccResult> bres;
  if (Status s = run_searches(kernel, src, back, &bres); !s.ok()) {
    release();
    return s;
  }
  for (size_t i = 0; i < back.size(); ++i) {
    StereoMatch& m = (*matches)[back[i].feature];
    // kSummed keeps the check as it was before the rules (the back-search's argmax only);
    // kConsistent holds the back-match to the same rule as the forward one.
    const MultisizeDecision b = decide_multisize(bres[i], rule);
    const bool back_ok = rule.rule == MultisizeRule::kSummed ? bres[i].valid : b.accepted();
    // The back-match is of a patch cut at the rounded match, so compare with the same
    // rounding offset removed.
    const cv::Point2f shift(m.dst.x - cvRound(m.dst.x), m.dst.y - cvRound(m.dst.y));
    const cv::Point2f back_peak = o.subpixel ? b.subpixel : cv::Point2f(b.peak);
    const cv::Point2f back_pt = back_peak + shift;
    if (!back_ok || std::hypot(back_pt.x - m.src.x, back_pt.y - m.src.y) > o.consistency_tol_px)
      m.reject = MatchReject::kInconsistent;
  }
  release();
  return Status::Ok();
}

}  // namespace gazeflow
