// Vertical-cylinder RANSAC (§4.2.1): algebraic circle guess, Levenberg-Marquardt on the
// point-to-surface distance, inliers by eq. 4.15, final fit on all inliers (eq. 4.16).
#include "engine/model/cylinder_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace gazeflow {

Status CylinderFitOptions::Check() const {
  if (!(inlier_threshold_mm > 0))
    return Status::Error("cylinder fit: inlier_threshold_mm must be > 0");
  if (sample_size < 3) return Status::Error("cylinder fit: sample_size must be >= 3");
  if (max_iterations < 1) return Status::Error("cylinder fit: max_iterations must be >= 1");
  if (!(confidence > 0 && confidence < 1))
    return Status::Error("cylinder fit: confidence must be in (0, 1)");
  if (!(min_radius_mm > 0 && max_radius_mm > min_radius_mm))
    return Status::Error("cylinder fit: need 0 < min_radius_mm < max_radius_mm");
  if (refine_rounds < 1) return Status::Error("cylinder fit: refine_rounds must be >= 1");
  return Status::Ok();
}

bool fit_circle_algebraic(std::span<const cv::Vec3d> points, Cylinder* cylinder) {
  if (points.size() < 3) return false;
  // Centred coordinates keep the normal equations well conditioned at z ~ 800 mm.
  double mx = 0, mz = 0;
  for (const cv::Vec3d& p : points) mx += p[0], mz += p[2];
  mx /= points.size();
  mz /= points.size();
  // x^2 + z^2 + D x + E z + F = 0, linear least squares in (D, E, F).
  Eigen::MatrixXd A(points.size(), 3);
  Eigen::VectorXd b(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const double x = points[i][0] - mx, z = points[i][2] - mz;
    A.row(i) << x, z, 1.0;
    b[i] = -(x * x + z * z);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 3) return false;
  const Eigen::Vector3d s = qr.solve(b);
  const double cx = -s[0] / 2, cz = -s[1] / 2;
  const double r2 = cx * cx + cz * cz - s[2];
  if (!(r2 > 0) || !std::isfinite(r2)) return false;
  *cylinder = {cx + mx, cz + mz, std::sqrt(r2)};
  return true;
}

bool fit_circle_geometric(std::span<const cv::Vec3d> points, Cylinder* cylinder) {
  if (points.size() < 3) return false;
  auto cost = [&](const Eigen::Vector3d& t) {
    double c = 0;
    for (const cv::Vec3d& p : points) {
      const double e = std::hypot(p[0] - t[0], p[2] - t[1]) - t[2];
      c += e * e;
    }
    return c;
  };
  Eigen::Vector3d theta(cylinder->x_mm, cylinder->z_mm, cylinder->radius_mm);
  double current = cost(theta);
  double lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < 50 && !converged; ++it) {
    Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    for (const cv::Vec3d& p : points) {
      const double dx = theta[0] - p[0], dz = theta[1] - p[2];
      const double d = std::max(std::hypot(dx, dz), 1e-12);
      const Eigen::Vector3d J(dx / d, dz / d, -1.0);  // dE_k / d(x, z, r)
      JtJ += J * J.transpose();
      Jte += J * (d - theta[2]);
    }
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix3d H = JtJ;
      H.diagonal() *= 1.0 + lambda;
      const Eigen::Vector3d step = H.ldlt().solve(-Jte);
      const Eigen::Vector3d next = theta + step;
      const double c = cost(next);
      if (std::isfinite(c) && c <= current) {
        const double gain = current - c;
        theta = next;
        current = c;
        lambda = std::max(lambda / 10, 1e-9);
        improved = true;
        converged = step.norm() < 1e-10 || gain < 1e-14 * (1 + current);
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  if (!theta.allFinite()) return false;
  *cylinder = {theta[0], theta[1], std::abs(theta[2])};
  return true;
}

namespace {

double mean_z(std::span<const cv::Vec3d> points) {
  double s = 0;
  for (const cv::Vec3d& p : points) s += p[2];
  return s / points.size();
}

// Fits a cylinder to a subset: algebraic guess refined geometrically (eq. 4.13), then the
// plausibility tests: radius range and the axis behind the (front-facing) points.
bool fit_subset(std::span<const cv::Vec3d> subset, const CylinderFitOptions& options,
                Cylinder* cylinder) {
  Cylinder c;
  if (!fit_circle_algebraic(subset, &c) || !fit_circle_geometric(subset, &c)) return false;
  if (c.radius_mm < options.min_radius_mm || c.radius_mm > options.max_radius_mm) return false;
  if (c.z_mm <= mean_z(subset)) return false;
  *cylinder = c;
  return true;
}

// Eq. 4.15, with the sum of inlier |E_k| as a tie-break between equal counts.
int score(std::span<const cv::Vec3d> points, const Cylinder& c, double threshold,
          std::vector<bool>* inliers, double* sum_abs) {
  int n = 0;
  *sum_abs = 0;
  if (inliers) inliers->assign(points.size(), false);
  for (size_t i = 0; i < points.size(); ++i) {
    const double e = std::abs(c.residual(points[i]));
    if (e < threshold) {
      ++n;
      *sum_abs += e;
      if (inliers) (*inliers)[i] = true;
    }
  }
  return n;
}

}  // namespace

Status fit_vertical_cylinder(std::span<const cv::Vec3d> points, const CylinderFitOptions& options,
                             std::mt19937& rng, CylinderFitResult* result) {
  if (Status s = options.Check(); !s.ok()) return s;
  const int n = static_cast<int>(points.size());
  if (n < options.sample_size)
    return Status::Error("cylinder fit: " + std::to_string(n) + " points, need at least " +
                         std::to_string(options.sample_size));

  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::vector<cv::Vec3d> sample(options.sample_size);
  Cylinder best;
  int best_count = 0;
  double best_sum = std::numeric_limits<double>::infinity();
  long needed = options.max_iterations;
  int it = 0;
  for (; it < options.max_iterations && it < needed; ++it) {
    // Partial Fisher-Yates: the first sample_size entries become a uniform random subset.
    for (int k = 0; k < options.sample_size; ++k) {
      std::uniform_int_distribution<int> pick(k, n - 1);
      std::swap(order[k], order[pick(rng)]);
      sample[k] = points[order[k]];
    }
    Cylinder c;
    if (!fit_subset(sample, options, &c)) continue;
    double sum = 0;
    const int count = score(points, c, options.inlier_threshold_mm, nullptr, &sum);
    if (count > best_count || (count == best_count && sum < best_sum)) {
      best = c;
      best_count = count;
      best_sum = sum;
      // Standard adaptive bound: iterations for `confidence` of one all-inlier sample.
      const double w = static_cast<double>(count) / n;
      const double p_good = std::pow(w, options.sample_size);
      if (p_good >= 1.0) {
        needed = it + 1;
      } else if (p_good > 0) {
        const double k = std::log(1 - options.confidence) / std::log(1 - p_good);
        needed = static_cast<long>(std::min<double>(std::ceil(k), options.max_iterations));
      }
    }
  }
  if (best_count < options.sample_size)
    return Status::Error("cylinder fit: no plausible cylinder among " + std::to_string(n) +
                         " points after " + std::to_string(it) + " iterations");

  // Eq. 4.16: refit on all inliers; the inlier set is recomputed at the refined θ.
  std::vector<bool> inliers;
  double sum = 0;
  score(points, best, options.inlier_threshold_mm, &inliers, &sum);
  for (int round = 0; round < options.refine_rounds; ++round) {
    std::vector<cv::Vec3d> in;
    for (int i = 0; i < n; ++i)
      if (inliers[i]) in.push_back(points[i]);
    Cylinder refined = best;
    if (!fit_circle_geometric(in, &refined)) break;
    std::vector<bool> next;
    const int count = score(points, refined, options.inlier_threshold_mm, &next, &sum);
    if (count < options.sample_size) break;
    best = refined;
    const bool stable = next == inliers;
    inliers = std::move(next);
    if (stable) break;
  }

  result->cylinder = best;
  result->inliers = inliers;
  result->iterations = it;
  result->n_inliers = 0;
  double sq = 0;
  for (int i = 0; i < n; ++i) {
    if (!inliers[i]) continue;
    ++result->n_inliers;
    const double e = best.residual(points[i]);
    sq += e * e;
  }
  result->rms_mm = std::sqrt(sq / std::max(result->n_inliers, 1));
  return Status::Ok();
}

}  // namespace gazeflow
