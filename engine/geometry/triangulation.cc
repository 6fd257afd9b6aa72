// Linear triangulation (the thesis' A P = b of eq. 4.11, on undistorted normalized
// coordinates) followed by Gauss-Newton on the pixel reprojection error of both images.
#include "engine/geometry/triangulation.h"

#include <cmath>
#include <limits>

#include "engine/geometry/projection.h"

namespace gazeflow {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Residuals (projected - measured) of both images, px; false if X is behind a camera.
bool residuals(const StereoRig& rig, const cv::Vec3d& X, const cv::Point2d& right_px,
               const cv::Point2d& left_px, cv::Vec4d* r) {
  cv::Point2d pr, pl;
  if (!project(rig, Camera::kRight, X, &pr) || !project(rig, Camera::kLeft, X, &pl)) return false;
  *r = cv::Vec4d(pr.x - right_px.x, pr.y - right_px.y, pl.x - left_px.x, pl.y - left_px.y);
  return true;
}

// Eq. 4.11: each image gives two rows (u P3 - P1, v P3 - P2) . (X, 1) = 0 for the
// normalized projection matrices [I|0] and [R|T]; solved in the least-squares sense.
bool linear_point(const StereoRig& rig, const cv::Point2d& nr, const cv::Point2d& nl,
                  cv::Vec3d* X) {
  cv::Matx34d P[2];
  P[0] = cv::Matx34d::eye();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) P[1](r, c) = rig.R(r, c);
    P[1](r, 3) = rig.T[r];
  }
  const cv::Point2d n[2] = {nr, nl};
  cv::Matx43d A;
  cv::Vec4d b;
  for (int cam = 0; cam < 2; ++cam) {
    const double uv[2] = {n[cam].x, n[cam].y};
    for (int k = 0; k < 2; ++k) {
      const int row = 2 * cam + k;
      for (int c = 0; c < 3; ++c) A(row, c) = uv[k] * P[cam](2, c) - P[cam](k, c);
      b[row] = -(uv[k] * P[cam](2, 3) - P[cam](k, 3));
    }
  }
  cv::Vec3d sol;
  if (!cv::solve(A, b, sol, cv::DECOMP_SVD)) return false;
  *X = sol;
  return std::isfinite(sol[0]) && std::isfinite(sol[1]) && std::isfinite(sol[2]);
}

void refine_point(const StereoRig& rig, const cv::Point2d& right_px, const cv::Point2d& left_px,
                  int max_iterations, cv::Vec3d* X) {
  constexpr double kStep = 1e-3;  // mm, central differences (faces lie 400-1500 mm away)
  cv::Vec4d r;
  if (!residuals(rig, *X, right_px, left_px, &r)) return;
  for (int it = 0; it < max_iterations; ++it) {
    cv::Matx<double, 4, 3> J;
    for (int c = 0; c < 3; ++c) {
      cv::Vec3d plus = *X, minus = *X;
      plus[c] += kStep;
      minus[c] -= kStep;
      cv::Vec4d rp, rm;
      if (!residuals(rig, plus, right_px, left_px, &rp) ||
          !residuals(rig, minus, right_px, left_px, &rm))
        return;
      for (int k = 0; k < 4; ++k) J(k, c) = (rp[k] - rm[k]) / (2 * kStep);
    }
    cv::Vec3d delta;
    if (!cv::solve(J.t() * J, -(J.t() * r), delta, cv::DECOMP_CHOLESKY)) return;
    cv::Vec4d r_new;
    const cv::Vec3d X_new = *X + delta;
    // Keep only steps that do not increase the error: the linear point is already close.
    if (!residuals(rig, X_new, right_px, left_px, &r_new) || r_new.dot(r_new) > r.dot(r)) return;
    *X = X_new;
    r = r_new;
    if (cv::norm(delta) < 1e-9) return;
  }
}

}  // namespace

TriangulatedPoint triangulate(const StereoRig& rig, const cv::Point2d& right_px,
                              const cv::Point2d& left_px, const TriangulationOptions& options) {
  TriangulatedPoint out;
  out.error_right_px = out.error_left_px = kInf;
  const cv::Point2d nr = undistort_to_normalized(rig.right, right_px);
  const cv::Point2d nl = undistort_to_normalized(rig.left, left_px);
  cv::Vec3d X;
  if (!linear_point(rig, nr, nl, &X)) return out;
  if (options.refine) refine_point(rig, right_px, left_px, options.max_iterations, &X);
  cv::Vec4d r;
  if (!residuals(rig, X, right_px, left_px, &r)) return out;
  out.X = X;
  out.error_right_px = std::hypot(r[0], r[1]);
  out.error_left_px = std::hypot(r[2], r[3]);
  out.valid = true;
  return out;
}

std::vector<TriangulatedPoint> triangulate(const StereoRig& rig,
                                           std::span<const cv::Point2d> right_px,
                                           std::span<const cv::Point2d> left_px,
                                           const TriangulationOptions& options) {
  std::vector<TriangulatedPoint> out;
  if (right_px.size() != left_px.size()) return out;
  out.reserve(right_px.size());
  for (size_t i = 0; i < right_px.size(); ++i)
    out.push_back(triangulate(rig, right_px[i], left_px[i], options));
  return out;
}

}  // namespace gazeflow
