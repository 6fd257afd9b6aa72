// The multisize stereo decision at depth edges and on slanted surfaces: summed rule, size-
// consistent rule and StereoSGBM on the same corners of ray-traced scenes with exact truth.
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/engine/match/rectified_stereo_eval.h"
#include "tests/engine/match/synthetic_stereo_scene.h"

namespace gazeflow {
namespace {

constexpr int kSide = 91;  // the largest stereo size: corners keep its half side from the border

// The scene's pair and its corners with known truth (corners hidden from the right camera
// have no correct match and are left out, like the unknowns of Middlebury's truth).
RectifiedCase scene_case(const synthetic::Scene& scene) {
  RectifiedCase c;
  c.name = scene.name;
  c.left = synthetic::render(scene, false);
  c.right = synthetic::render(scene, true);
  c.max_disparity = 128;
  const cv::Mat edge_distance = synthetic::depth_edge_distance(scene);
  const int h = kSide / 2;
  for (const cv::Point2f& p : stereo_test_corners(c.left)) {
    const int x = cvRound(p.x), y = cvRound(p.y);
    if (x < h || y < h || x >= c.left.cols - h || y >= c.left.rows - h) continue;
    const double d = synthetic::true_disparity(scene, p);
    if (std::isnan(d)) continue;
    c.corners.push_back(p);
    c.truth.push_back(d);
    c.near_edge.push_back(edge_distance.at<float>(y, x) <= h);
  }
  return c;
}

struct Comparison {
  CaseScores summed, consistent, sgbm;
  int fallbacks = 0;  // consistent-rule matches decided on fewer than all sizes
};

Comparison compare(const synthetic::Scene& scene) {
  const RectifiedCase c = scene_case(scene);
  EXPECT_GT(c.corners.size(), 150u);
  auto kernel = make_ncc_kernel_cpu();
  StereoMatchOptions o;  // sizes 25/61/91, h_tc 0.5, consistency check
  Comparison r;
  o.rule = MultisizeRule::kSummed;
  r.summed = score_multisize(*kernel, c, o);
  o.rule = MultisizeRule::kConsistent;
  std::vector<StereoMatch> m;
  r.consistent = score_multisize(*kernel, c, o, &m);
  for (const StereoMatch& s : m) r.fallbacks += s.accepted() && s.sizes_used < 3;
  r.sgbm = score_sgbm(c);
  std::printf("%s: %d corners, %d within %d px of a depth edge\n", c.name.c_str(), r.summed.all.corners,
              r.summed.edge.corners, kSide / 2);
  print_score("summed (eq. 4.8-4.9)", r.summed);
  print_score("size-consistent", r.consistent);
  print_score("StereoSGBM HH", r.sgbm);
  std::printf("  (%d size-consistent matches fell back to the smaller sizes)\n", r.fallbacks);
  return r;
}

// Two fronto-parallel boards (80 and 56 px) before the background (37 px). Measured:
// summed 76.2 % / 95.7 %, consistent 87.2 % / 96.9 %, SGBM 93.7 % / 98.3 %. The errors
// left are T-junctions on the boards' outlines whose every patch size sees the background
// texture that makes the corner, while the corner's pixel lies on the board: no rule over
// the sizes can move those, SGBM's per-pixel smoothness does.
TEST(DepthEdgeStereo, StepEdges) {
  const Comparison r = compare(synthetic::step_scene());
  EXPECT_GT(r.consistent.all.accepted_frac(), 0.86);
  EXPECT_GT(r.consistent.all.correct_frac(), 0.96);
  EXPECT_GE(r.consistent.all.accepted_frac(), r.summed.all.accepted_frac());
  EXPECT_GT(r.consistent.all.correct_frac(), r.summed.all.correct_frac());
  EXPECT_GT(r.consistent.edge.correct_frac(), r.summed.edge.correct_frac());
  EXPECT_GT(r.fallbacks, 0);
}

// A board turned 65 degrees (0.2 px of disparity per px). Measured: summed 82.6 % / 88.7 %,
// consistent 91.1 % / 95.7 %, SGBM 93.9 % / 98.9 %. What stays wrong is 1-1.5 px off: a
// fronto-parallel patch, even the 25 px one, spans 5 px of disparity here and peaks at its
// strongest texture's disparity rather than its centre's.
TEST(DepthEdgeStereo, SlantedPlane) {
  const Comparison r = compare(synthetic::slanted_scene());
  EXPECT_GT(r.consistent.all.accepted_frac(), 0.89);
  EXPECT_GT(r.consistent.all.correct_frac(), 0.945);
  EXPECT_GE(r.consistent.all.accepted_frac(), r.summed.all.accepted_frac());
  EXPECT_GT(r.consistent.all.correct_frac(), r.summed.all.correct_frac() + 0.05);
  EXPECT_GT(r.fallbacks, 0);
}

// Head-sized cylinders seen at 40-90 degrees on their sides, like a turned face. Measured:
// summed 94.1 % / 100 %, consistent 95.3 % / 100 %, SGBM 84.7 % / 99.3 %.
TEST(DepthEdgeStereo, GrazingCylinders) {
  const Comparison r = compare(synthetic::cylinder_scene());
  EXPECT_GT(r.consistent.all.accepted_frac(), 0.94);
  EXPECT_GT(r.consistent.all.correct_frac(), 0.99);
  EXPECT_GE(r.consistent.all.accepted_frac(), r.summed.all.accepted_frac());
  EXPECT_GE(r.consistent.all.correct_frac(), r.sgbm.all.correct_frac());
}

}  // namespace
}  // namespace gazeflow
