// The per-size and partial-sum peaks of NccResult::prefix_peaks on every backend, against
// the same analysis done in double precision on ZNCC maps computed from the definition.
#include <algorithm>
#include <cmath>

#include "tests/kernels/backend_fixture.h"
#include "tests/kernels/ncc_cases.h"

namespace gazeflow {
namespace {

class NccPrefixPeaksTest : public BackendTest {};

// Map values within this of each other are ties for the argmax: the backends' float maps
// are within 1e-5 of the exact ZNCC, so a kernel may pick either.
constexpr double kTie = 1e-4;

// Exact per-size ZNCC maps of job i over its clipped window.
std::vector<cv::Mat> exact_maps(const Case& c, size_t i, const cv::Rect& w) {
  const NccTexture& t = c.textures[c.jobs[i].texture];
  const int h = t.sizes.back() / 2;
  std::vector<cv::Mat> maps;
  for (int s : t.sizes) {
    const cv::Mat templ = t.patch(cv::Rect(h - s / 2, h - s / 2, s, s));
    cv::Mat m(w.size(), CV_64F);
    for (int y = 0; y < w.height; ++y)
      for (int x = 0; x < w.width; ++x)
        m.at<double>(y, x) = exact_zncc(c.images[c.jobs[i].image], templ, w.x + x, w.y + y);
    maps.push_back(m);
  }
  return maps;
}

// The parabola vertex offset of ncc_peak.cc, in double; den is its curvature.
double vertex(double a, double b, double c, double* den) {
  *den = a - 2 * b + c;
  return *den < 0 ? std::clamp(0.5 * (a - c) / *den, -0.5, 0.5) : 0.0;
}

// Whether `sub` is the sub-pixel refinement of candidate q of m (within 0.01 px; a flat
// peak, whose tiny curvature amplifies the float error, within 0.5).
bool refines(const cv::Mat& m, cv::Point q, cv::Point2f sub) {
  double den_x = 0, den_y = 0, dx = 0, dy = 0;
  if (q.x > 0 && q.x < m.cols - 1)
    dx = vertex(m.at<double>(q.y, q.x - 1), m.at<double>(q), m.at<double>(q.y, q.x + 1), &den_x);
  if (q.y > 0 && q.y < m.rows - 1)
    dy = vertex(m.at<double>(q.y - 1, q.x), m.at<double>(q), m.at<double>(q.y + 1, q.x), &den_y);
  const double tol_x = std::abs(den_x) > 1e-2 ? 0.01 : 0.5, tol_y = std::abs(den_y) > 1e-2 ? 0.01 : 0.5;
  return std::abs(sub.x - (q.x + dx)) <= tol_x && std::abs(sub.y - (q.y + dy)) <= tol_y;
}

// Expects `sub` (window coordinates) to be the sub-pixel argmax of m over `area`: refined
// from an integer candidate within 0.5 px of it that is a maximum up to ties, and the
// exact argmax itself when no other candidate ties with it.
void expect_peak(const cv::Mat& m, const cv::Rect& area, cv::Point2f sub, const std::string& what) {
  double best = -1e9;
  cv::Point arg;
  for (int y = area.y; y < area.br().y; ++y)
    for (int x = area.x; x < area.br().x; ++x)
      if (m.at<double>(y, x) > best) best = m.at<double>(y, x), arg = {x, y};
  int near_best = 0;
  for (int y = area.y; y < area.br().y; ++y)
    for (int x = area.x; x < area.br().x; ++x) near_best += m.at<double>(y, x) > best - kTie;
  bool found = false;
  for (int y = static_cast<int>(std::floor(sub.y - 0.5f)); y <= std::ceil(sub.y + 0.5f); ++y)
    for (int x = static_cast<int>(std::floor(sub.x - 0.5f)); x <= std::ceil(sub.x + 0.5f); ++x) {
      const cv::Point q(x, y);
      if (!area.contains(q) || std::abs(x - sub.x) > 0.5f + 1e-4f || std::abs(y - sub.y) > 0.5f + 1e-4f)
        continue;
      if (near_best == 1 && q != arg) continue;
      found |= m.at<double>(q) > best - kTie && refines(m, q, sub);
    }
  EXPECT_TRUE(found) << what << ": (" << sub.x << ", " << sub.y << ") is not the peak at ("
                     << arg.x << ", " << arg.y << ")";
}

void expect_prefix_peaks(NccKernel& kernel, const Case& c) {
  const Run got = run_case(kernel, c);
  int checked = 0;
  for (size_t i = 0; i < c.jobs.size(); ++i) {
    const NccResult& r = got.results[i];
    if (!r.valid) continue;
    const cv::Rect w = r.window;
    const std::vector<cv::Mat> exact = exact_maps(c, i, w);
    const int K = static_cast<int>(exact.size());
    ASSERT_EQ(r.n_sizes, K);
    // The last prefix is the combined peak, field for field.
    const NccPeak& all = r.prefix_peaks[K - 1];
    EXPECT_EQ(all.peak, r.peak) << "job " << i;
    EXPECT_EQ(all.subpixel, r.subpixel) << "job " << i;
    EXPECT_EQ(all.score, r.score) << "job " << i;
    EXPECT_EQ(all.size_scores, r.size_scores) << "job " << i;
    cv::Mat sum = cv::Mat::zeros(w.size(), CV_64F);
    for (int j = 0; j < K; ++j) {
      sum += exact[j];
      const NccPeak& p = r.prefix_peaks[j];
      const std::string what = "job " + std::to_string(i) + " prefix " + std::to_string(j);
      const cv::Point at = p.peak - w.tl();
      ASSERT_TRUE(cv::Rect(0, 0, w.width, w.height).contains(at)) << what;
      expect_peak(sum, cv::Rect(0, 0, w.width, w.height), p.subpixel - cv::Point2f(w.tl()), what);
      double best;
      cv::minMaxLoc(sum, nullptr, &best);
      EXPECT_GT(sum.at<double>(at), best - kTie) << what << ": the integer peak is no maximum";
      EXPECT_LE(std::abs(p.subpixel.x - at.x - w.x), 0.5f) << what;
      EXPECT_LE(std::abs(p.subpixel.y - at.y - w.y), 0.5f) << what;
      EXPECT_NEAR(p.score, sum.at<double>(at), kTie) << what;
      const cv::Rect near = cv::Rect(at.x - kNccSizePeakRadius, at.y - kNccSizePeakRadius,
                                     2 * kNccSizePeakRadius + 1, 2 * kNccSizePeakRadius + 1) &
                            cv::Rect(0, 0, w.width, w.height);
      for (int k = 0; k < K; ++k) {
        EXPECT_NEAR(p.size_scores[k], exact[k].at<double>(at), kTie) << what << " size " << k;
        expect_peak(exact[k], near, p.size_peaks[k] - cv::Point2f(w.tl()),
                    what + " size peak " + std::to_string(k));
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST_P(NccPrefixPeaksTest, MatchExactAnalysisOnRandomImagesTrackingSizes) {
  Case c = make_case({random_image(400, 300, 21), random_image(400, 300, 22)}, {21, 41, 61}, 10,
                     25, 19, 5);
  expect_prefix_peaks(ncc(), c);
}

TEST_P(NccPrefixPeaksTest, MatchExactAnalysisOnStereoStrips) {
  cv::Mat left = sample_image("aloeL.jpg"), right = sample_image("aloeR.jpg");
  ASSERT_FALSE(left.empty()) << "opencv-doc sample images missing (scripts/setup installs them)";
  // Aloe strips: the sizes often peak apart (the depth edges this field exists for).
  Case c = make_case({right, left}, {25, 61, 91}, 8, 120, 7, 13);
  expect_prefix_peaks(ncc(), c);
}

TEST_P(NccPrefixPeaksTest, MatchExactAnalysisWithFourSizes) {
  cv::Mat img = sample_image("baboon.jpg");
  ASSERT_FALSE(img.empty());
  Case c = make_case({img}, {9, 15, 31, 45}, 8, 20, 17, 3);
  expect_prefix_peaks(ncc(), c);
}

// A texture cut at a known place: every size and every partial sum peaks exactly there.
TEST_P(NccPrefixPeaksTest, EverySizePeaksAtTheCutPosition) {
  cv::Mat img = random_image(400, 300, 5);
  NccTexture t{img(cv::Rect(200 - 30, 150 - 30, 61, 61)).clone(), {21, 41, 61}};
  int id;
  ASSERT_TRUE(ncc().add_texture(t, &id).ok());
  NccJob j{0, id, cv::Rect(184, 140, 33, 33)};
  std::vector<NccResult> r(1);
  ASSERT_TRUE(ncc().run(std::span<const cv::Mat>(&img, 1), std::span<const NccJob>(&j, 1), r).ok());
  for (int p = 0; p < 3; ++p) {
    EXPECT_EQ(r[0].prefix_peaks[p].peak, cv::Point(200, 150)) << "prefix " << p;
    EXPECT_NEAR(r[0].prefix_peaks[p].score, p + 1.0, 1e-4);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(r[0].prefix_peaks[p].size_peaks[k].x, 200, 0.05) << p << " " << k;
      EXPECT_NEAR(r[0].prefix_peaks[p].size_peaks[k].y, 150, 0.05) << p << " " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, NccPrefixPeaksTest, ::testing::Values("cpu", "vulkan"),
                         backend_param_name);

}  // namespace
}  // namespace gazeflow
