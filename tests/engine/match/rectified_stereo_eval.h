// Scoring of stereo matchers on a rectified pair with known disparity at Harris corners:
// the multisize matcher along rows (either decision rule) and StereoSGBM at the same corners.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/match/stereo_matcher.h"

namespace gazeflow {

struct StereoScore {
  int corners = 0, accepted = 0, correct = 0;  // correct: within 1 px of the truth
  double accepted_frac() const { return corners ? double(accepted) / corners : 0; }
  double correct_frac() const { return accepted ? double(correct) / accepted : 0; }
};

// Left-to-right matching of `corners`, whose true disparities (u_left - u_right) are
// `truth`; `near_edge` marks corners whose largest patch reaches a depth edge.
struct RectifiedCase {
  std::string name;
  cv::Mat left, right;
  std::vector<cv::Point2f> corners;
  std::vector<double> truth;
  std::vector<bool> near_edge;
  int max_disparity = 256;  // a multiple of 16 (StereoSGBM)
};

// The Harris corners every stereo test matches: 600 at most, quality 0.01, 10 px apart.
inline std::vector<cv::Point2f> stereo_test_corners(const cv::Mat& left) {
  std::vector<cv::Point2f> all;
  cv::goodFeaturesToTrack(left, all, 600, 0.01, 10, cv::noArray(), 3, true, 0.04);
  return all;
}

struct CaseScores {
  StereoScore all, edge;
};

inline void add_to(StereoScore* t, bool accepted, bool correct) {
  ++t->corners;
  t->accepted += accepted;
  t->correct += accepted && correct;
}

inline void add_to(CaseScores* s, const RectifiedCase& c, size_t i, bool accepted, double disparity) {
  const bool correct = std::abs(disparity - c.truth[i]) <= 1.0;
  add_to(&s->all, accepted, correct);
  if (!c.near_edge.empty() && c.near_edge[i]) add_to(&s->edge, accepted, correct);
}

// The multisize matcher with `options` (the pair is rectified: candidate centres are the
// row of the corner, disparity 0 .. max_disparity-1, and back along the row).
inline CaseScores score_multisize(NccKernel& kernel, const RectifiedCase& c,
                                  const StereoMatchOptions& options,
                                  std::vector<StereoMatch>* out = nullptr) {
  const int D = c.max_disparity;
  WindowFn fwd = [D](const cv::Point2f& p) {
    return std::vector<cv::Rect>{cv::Rect(cvRound(p.x) - D + 1, cvRound(p.y), D, 1)};
  };
  WindowFn back = [D](const cv::Point2f& p) {
    return std::vector<cv::Rect>{cv::Rect(cvRound(p.x), cvRound(p.y), D, 1)};
  };
  std::vector<StereoMatch> m;
  const Status s = match_stereo(kernel, c.left, c.right, c.corners, fwd, back, options, &m);
  EXPECT_TRUE(s.ok()) << s.message();
  CaseScores sc;
  for (size_t i = 0; i < c.corners.size() && i < m.size(); ++i)
    add_to(&sc, c, i, m[i].accepted(), m[i].src.x - m[i].dst.x);
  if (out) *out = std::move(m);
  return sc;
}

// OpenCV's StereoSGBM (MODE_HH) read at the rounded corners.
inline CaseScores score_sgbm(const RectifiedCase& c) {
  auto sgbm = cv::StereoSGBM::create(0, c.max_disparity, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2,
                                     cv::StereoSGBM::MODE_HH);
  cv::Mat d16;
  sgbm->compute(c.left, c.right, d16);
  CaseScores sc;
  for (size_t i = 0; i < c.corners.size(); ++i) {
    const short v = d16.at<short>(cvRound(c.corners[i].y), cvRound(c.corners[i].x));
    add_to(&sc, c, i, v >= 0, v / 16.0);
  }
  return sc;
}

inline void print_score(const char* what, const CaseScores& s) {
  std::printf("  %-22s accepted %5.1f%%, within 1 px %5.1f%%   near edges: accepted %5.1f%%, within 1 px %5.1f%%\n",
              what, 100 * s.all.accepted_frac(), 100 * s.all.correct_frac(),
              100 * s.edge.accepted_frac(), 100 * s.edge.correct_frac());
}

}  // namespace gazeflow
