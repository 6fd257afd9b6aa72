// Generic RANSAC (§5.3.3, [Fischler 81]) in COLMAP's shape: a template over an estimator that
// declares X_t, Y_t, M_t, kMinNumSamples, Estimate() and Residuals(); no virtual calls.
//
//   struct Estimator {
//     using X_t = ...; using Y_t = ...; using M_t = ...;
//     static constexpr int kMinNumSamples = 7;
//     bool Estimate(const std::vector<X_t>& x, const std::vector<Y_t>& y, M_t* model) const;
//     void Residuals(const std::vector<X_t>& x, const std::vector<Y_t>& y, const M_t& model,
//                    std::vector<double>* residuals) const;  // same units as max_residual
//   };
//   std::mt19937 rng(seed);
//   RansacReport<Pose> r = ransac(estimator, model_points, image_points, options, rng);
//
// The result depends only on the data, the options and the rng state, unless the caller opts in
// to the wall-clock budget of live mode (time_budget_ms > 0, the thesis' ~15 ms limit).
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "base/status.h"

namespace gazeflow {

struct RansacOptions {
  // Inlier threshold on the residual (reprojection distance, px). §5.3.3 targets 3 px.
  double max_residual = 3.0;
  // Hard bound on the number of hypotheses.
  int max_iterations = 200;
  // Hypotheses always tried before the confidence stop may end the loop.
  int min_iterations = 10;
  // Stop once an all-inlier sample has been drawn with this probability (standard bound
  // log(1 - p) / log(1 - w^s), w = best inlier ratio so far). Deterministic.
  double confidence = 0.99;
  // A model needs at least this many inliers to be reported as a success.
  int min_inliers = 7;
  // Live mode only: stop after this much wall time (ms). 0 = off (results stay deterministic).
  double time_budget_ms = 0.0;

  Status Check() const;
};

template <class Model>
struct RansacReport {
  bool success = false;
  Model model{};
  std::vector<char> inlier_mask;  // 1 for inliers of `model`, same order as the input
  int num_inliers = 0;
  int num_iterations = 0;          // hypotheses drawn
  double inlier_residual_sum = 0;  // sum of inlier residuals of `model`
  bool hit_time_budget = false;
};

// Uniform integer in [0, n) from the raw engine output by rejection, so the draws are the same
// with every standard library (std::uniform_int_distribution is implementation-defined).
inline uint32_t ransac_uniform_index(std::mt19937& rng, uint32_t n) {
  const uint32_t limit = std::numeric_limits<uint32_t>::max() -
                         std::numeric_limits<uint32_t>::max() % n;
  uint32_t v;
  do {
    v = static_cast<uint32_t>(rng());
  } while (v >= limit);
  return v % n;
}

// Number of hypotheses needed to reach `confidence` with inlier ratio w and sample size s.
inline int ransac_required_iterations(int num_inliers, int num_points, int sample_size,
                                      double confidence, int max_iterations) {
  const double w = static_cast<double>(num_inliers) / num_points;
  const double p_good = std::pow(w, sample_size);
  if (p_good >= 1.0) return 0;
  if (p_good <= 0.0) return max_iterations;
  const double n = std::log(1.0 - confidence) / std::log(1.0 - p_good);
  if (!(n < max_iterations)) return max_iterations;
  return static_cast<int>(std::ceil(n));
}

template <class Estimator>
RansacReport<typename Estimator::M_t> ransac(const Estimator& estimator,
                                             const std::vector<typename Estimator::X_t>& x,
                                             const std::vector<typename Estimator::Y_t>& y,
                                             const RansacOptions& options, std::mt19937& rng) {
  using Clock = std::chrono::steady_clock;
  constexpr int kS = Estimator::kMinNumSamples;
  RansacReport<typename Estimator::M_t> report;
  const int n = static_cast<int>(x.size());
  report.inlier_mask.assign(x.size(), 0);
  if (n < kS || y.size() != x.size()) return report;

  const Clock::time_point start = Clock::now();
  std::vector<int> index(n);
  std::iota(index.begin(), index.end(), 0);
  std::vector<typename Estimator::X_t> xs(kS);
  std::vector<typename Estimator::Y_t> ys(kS);
  std::vector<double> residuals(n);
  typename Estimator::M_t model{};
  int best_inliers = 0;
  double best_sum = std::numeric_limits<double>::infinity();
  int needed = options.max_iterations;

  int it = 0;
  for (; it < options.max_iterations; ++it) {
    if (it >= options.min_iterations && it >= needed) break;
    if (options.time_budget_ms > 0 &&
        std::chrono::duration<double, std::milli>(Clock::now() - start).count() >
            options.time_budget_ms) {
      report.hit_time_budget = true;
      break;
    }
    // Partial Fisher-Yates: the first kS entries of `index` become the sample.
    for (int k = 0; k < kS; ++k) {
      const int j = k + static_cast<int>(ransac_uniform_index(rng, static_cast<uint32_t>(n - k)));
      std::swap(index[k], index[j]);
      xs[k] = x[index[k]];
      ys[k] = y[index[k]];
    }
    if (!estimator.Estimate(xs, ys, &model)) continue;
    estimator.Residuals(x, y, model, &residuals);
    int inliers = 0;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      if (residuals[i] <= options.max_residual) {
        ++inliers;
        sum += residuals[i];
      }
    }
    // Most inliers wins (§5.3.3); ties go to the smaller inlier residual sum.
    if (inliers > best_inliers || (inliers == best_inliers && inliers > 0 && sum < best_sum)) {
      best_inliers = inliers;
      best_sum = sum;
      report.model = model;
      needed = ransac_required_iterations(inliers, n, kS, options.confidence,
                                          options.max_iterations);
    }
  }
  report.num_iterations = it;
  if (best_inliers == 0) return report;

  estimator.Residuals(x, y, report.model, &residuals);
  for (int i = 0; i < n; ++i) report.inlier_mask[i] = residuals[i] <= options.max_residual;
  report.num_inliers = best_inliers;
  report.inlier_residual_sum = best_sum;
  report.success = best_inliers >= std::max(options.min_inliers, kS);
  return report;
}

}  // namespace gazeflow
