// The RANSAC template (§5.3.3) on a toy 2D line estimator: outlier rejection, the confidence
// stop, the iteration bound, determinism and options validation.
#include "engine/pose/ransac.h"

#include <chrono>

#include <gtest/gtest.h>

#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

// y = a x + b from two samples; residual |y - a x - b|.
struct LineEstimator {
  using X_t = double;
  using Y_t = double;
  using M_t = cv::Vec2d;
  static constexpr int kMinNumSamples = 2;
  mutable int calls = 0;
  bool Estimate(const std::vector<double>& x, const std::vector<double>& y, M_t* m) const {
    ++calls;
    if (x[0] == x[1]) return false;
    const double a = (y[1] - y[0]) / (x[1] - x[0]);
    *m = {a, y[0] - a * x[0]};
    return true;
  }
  void Residuals(const std::vector<double>& x, const std::vector<double>& y, const M_t& m,
                 std::vector<double>* r) const {
    r->resize(x.size());
    for (size_t i = 0; i < x.size(); ++i) (*r)[i] = std::abs(y[i] - m[0] * x[i] - m[1]);
  }
};

struct LineData {
  std::vector<double> x, y;
  std::vector<char> truth;
};

LineData make_line(int n, double outlier_ratio, uint32_t seed) {
  std::mt19937 rng(seed);
  LineData d;
  for (int i = 0; i < n; ++i) {
    const double x = i;
    const bool out = testing::uniform(rng, 0, 1) < outlier_ratio;
    d.x.push_back(x);
    d.y.push_back(2.0 * x + 1.0 + 0.01 * testing::gaussian(rng) +
                  (out ? testing::uniform(rng, 5, 50) : 0.0));
    d.truth.push_back(!out);
  }
  return d;
}

TEST(Ransac, FindsTheLineAndItsInliers) {
  const LineData d = make_line(100, 0.4, 11);
  RansacOptions o;
  o.max_residual = 0.1;
  o.max_iterations = 500;
  std::mt19937 rng(1);
  const auto r = ransac(LineEstimator{}, d.x, d.y, o, rng);
  ASSERT_TRUE(r.success);
  EXPECT_NEAR(r.model[0], 2.0, 1e-3);
  EXPECT_NEAR(r.model[1], 1.0, 0.05);
  EXPECT_EQ(r.inlier_mask, d.truth);
  int truth_inliers = 0;
  for (char c : d.truth) truth_inliers += c;
  EXPECT_EQ(r.num_inliers, truth_inliers);
  EXPECT_FALSE(r.hit_time_budget);
}

TEST(Ransac, ConfidenceStopsEarlyWithoutOutliers) {
  const LineData d = make_line(50, 0.0, 12);
  RansacOptions o;
  o.max_residual = 0.1;
  o.min_iterations = 5;
  std::mt19937 rng(2);
  LineEstimator est;
  const auto r = ransac(est, d.x, d.y, o, rng);
  ASSERT_TRUE(r.success);
  // Every sample is clean, the required count drops to 0: min_iterations hypotheses only.
  EXPECT_EQ(r.num_iterations, 5);
  EXPECT_EQ(est.calls, 5);
}

TEST(Ransac, RespectsMaxIterationsAndMinInliers) {
  const LineData d = make_line(60, 0.7, 13);
  RansacOptions o;
  o.max_residual = 0.1;
  o.max_iterations = 7;
  std::mt19937 rng(3);
  const auto r = ransac(LineEstimator{}, d.x, d.y, o, rng);
  EXPECT_EQ(r.num_iterations, 7);
  o.max_iterations = 300;
  o.min_inliers = 59;  // more than exist
  const auto r2 = ransac(LineEstimator{}, d.x, d.y, o, rng);
  EXPECT_FALSE(r2.success);
  EXPECT_GT(r2.num_inliers, 0);
}

TEST(Ransac, TooFewPoints) {
  std::mt19937 rng(4);
  const auto r = ransac(LineEstimator{}, {1.0}, {2.0}, RansacOptions{}, rng);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.num_iterations, 0);
  EXPECT_EQ(r.inlier_mask.size(), 1u);
}

TEST(Ransac, SameSeedSameResult) {
  const LineData d = make_line(80, 0.5, 14);
  RansacOptions o;
  o.max_residual = 0.1;
  std::mt19937 a(99), b(99), c(100);
  const auto ra = ransac(LineEstimator{}, d.x, d.y, o, a);
  const auto rb = ransac(LineEstimator{}, d.x, d.y, o, b);
  EXPECT_EQ(ra.model, rb.model);
  EXPECT_EQ(ra.inlier_mask, rb.inlier_mask);
  EXPECT_EQ(ra.num_iterations, rb.num_iterations);
  EXPECT_EQ(a(), b());  // the same number of draws
  const auto rc = ransac(LineEstimator{}, d.x, d.y, o, c);
  EXPECT_NE(ra.model, rc.model);  // a different sample sequence: a different exact model
}

// An estimator that takes 1 ms per hypothesis: the live-mode budget must end the loop.
struct SlowLineEstimator : LineEstimator {
  bool Estimate(const std::vector<double>& x, const std::vector<double>& y, M_t* m) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
    while (std::chrono::steady_clock::now() < until) {
    }
    return LineEstimator::Estimate(x, y, m);
  }
};

TEST(Ransac, TimeBudgetOnlyWhenAsked) {
  const LineData d = make_line(40, 0.7, 15);
  RansacOptions o;
  o.max_residual = 0.1;
  o.max_iterations = 50;
  o.min_iterations = 50;
  std::mt19937 rng(6);
  const auto off = ransac(SlowLineEstimator{}, d.x, d.y, o, rng);
  EXPECT_EQ(off.num_iterations, 50);
  EXPECT_FALSE(off.hit_time_budget);
  o.time_budget_ms = 5.0;
  const auto on = ransac(SlowLineEstimator{}, d.x, d.y, o, rng);
  EXPECT_TRUE(on.hit_time_budget);
  EXPECT_GE(on.num_iterations, 1);
  EXPECT_LT(on.num_iterations, 50);
}

TEST(Ransac, RequiredIterations) {
  EXPECT_EQ(ransac_required_iterations(10, 10, 7, 0.99, 200), 0);
  EXPECT_EQ(ransac_required_iterations(0, 10, 7, 0.99, 200), 200);
  // w = 0.7, s = 7: log(0.01) / log(1 - 0.7^7) = 53.9.
  EXPECT_EQ(ransac_required_iterations(21, 30, 7, 0.99, 200), 54);
  EXPECT_EQ(ransac_required_iterations(3, 30, 7, 0.99, 200), 200);
}

TEST(Ransac, UniformIndexCoversRange) {
  std::mt19937 rng(5);
  std::vector<int> hist(7, 0);
  for (int i = 0; i < 7000; ++i) ++hist[ransac_uniform_index(rng, 7)];
  for (int h : hist) EXPECT_NEAR(h, 1000, 150);
}

TEST(Ransac, OptionsCheck) {
  EXPECT_TRUE(RansacOptions{}.Check().ok());
  RansacOptions o;
  o.confidence = 1.0;
  EXPECT_NE(o.Check().message().find("confidence"), std::string::npos);
  o = RansacOptions{};
  o.min_iterations = o.max_iterations + 1;
  EXPECT_FALSE(o.Check().ok());
  o = RansacOptions{};
  o.time_budget_ms = -1;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazeflow
