// The Ceres backend of BundleAdjuster (§5.4.2): one ceres::Problem over the free model points and
// keyframe poses, eq. 5.21's reprojection residual with AutoDiff, Levenberg-Marquardt with a Schur
// elimination of the points.
#include <ceres/loss_function.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/rotation.h>
#include <ceres/solver.h>
#include <ceres/types.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "engine/ba/ba_problem_layout.h"
#include "engine/ba/ba_report.h"
#include "engine/ba/ba_reprojection_error.h"
#include "engine/ba/bundle_adjuster.h"
#include "engine/geometry/projection.h"

namespace gazeflow {
namespace {

// A measured pixel whose undistortion does not map back onto it within this (px) lies where the
// lens model is not invertible (far outside the calibrated image).
constexpr double kUndistortTolerancePx = 1e-3;

using PoseBlock = std::array<double, 6>;   // angle-axis (rad), t (mm): right_from_model
using PointBlock = std::array<double, 3>;  // X_model (mm)

PoseBlock to_block(const Pose& pose) {
  PoseBlock b{};
  ceres::RotationMatrixToAngleAxis(ceres::RowMajorAdapter3x3(pose.R.val), b.data());
  for (int i = 0; i < 3; ++i) b[3 + i] = pose.t[i];
  return b;
}

Pose from_block(const PoseBlock& b) {
  Pose pose;
  ceres::AngleAxisToRotationMatrix(b.data(), ceres::RowMajorAdapter3x3(pose.R.val));
  pose.t = cv::Vec3d(b[3], b[4], b[5]);
  return pose;
}

std::unique_ptr<ceres::LossFunction> make_loss(const BaOptions& options) {
  // Ceres applies the loss to the squared residual norm s = |r|^2; HuberLoss(a) and CauchyLoss(a)
  // are quadratic for |r| << a, so a is the scale in px.
  switch (options.loss) {
    case BaLoss::kHuber:
      return std::make_unique<ceres::HuberLoss>(options.loss_scale_px);
    case BaLoss::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(options.loss_scale_px);
    case BaLoss::kTrivial:
      break;
  }
  return nullptr;  // Ceres' plain least squares
}

BaTermination termination_of(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return BaTermination::kConverged;
    case ceres::NO_CONVERGENCE:
      return BaTermination::kMaxIterations;
    case ceres::FAILURE:
    case ceres::USER_FAILURE:
      break;
  }
  return BaTermination::kFailed;
}

bool sparse_available() {
  return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE);
}

class CeresBundleAdjuster final : public BundleAdjuster {
 public:
  explicit CeresBundleAdjuster(const BaOptions& options) : options_(options) {}
  Status solve(const BaProblem& problem, BaResult* result) override;

 private:
  ceres::Solver::Options solver_options(const BaLayout& layout) const;
  BaOptions options_;
};

ceres::Solver::Options CeresBundleAdjuster::solver_options(const BaLayout& layout) const {
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.max_num_iterations = options_.max_iterations;
  o.function_tolerance = options_.function_tolerance;
  o.gradient_tolerance = options_.gradient_tolerance;
  o.parameter_tolerance = options_.parameter_tolerance;
  o.num_threads = options_.num_threads;  // 1: bit-identical results (BaOptions)
  // No time limit: the result must depend on the data and the options only.
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  o.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  if (layout.num_free_points > 0 && layout.num_free_keyframes > 0) {
    o.linear_solver_type = options_.linear_solver == BaLinearSolver::kSparseSchur
                               ? ceres::SPARSE_SCHUR
                               : ceres::DENSE_SCHUR;
  } else {
    // Only points or only poses are free: a Schur solver needs blocks on both sides, and the
    // normal equations are block diagonal anyway.
    o.linear_solver_type = sparse_available() ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  }
  return o;
}

Status CeresBundleAdjuster::solve(const BaProblem& problem, BaResult* result) {
  if (!result) return Status::Error("BundleAdjuster::solve: null result");
  BaLayout layout;
  if (Status s = layout_ba_problem(problem, options_, &layout); !s.ok()) return s;
  const int n_obs = static_cast<int>(problem.observations.size());

  // Each used measurement undistorted once (see ba_reprojection_error.h).
  std::vector<cv::Point2d> observed(n_obs);
  for (int j = 0; j < n_obs; ++j) {
    if (!layout.observation_used[j]) continue;
    const BaObservation& o = problem.observations[j];
    const CameraIntrinsics& cam = intrinsics(problem.rig, o.camera);
    observed[j] = undistort_to_normalized(cam, o.pixel);
    const cv::Point2d back = distort_normalized(cam, observed[j]);
    if (!std::isfinite(observed[j].x) || !std::isfinite(observed[j].y) ||
        !(cv::norm(back - o.pixel) < kUndistortTolerancePx))
      return Status::Error("BaProblem: " + describe_observation(problem, j) +
                           ": the pixel cannot be undistorted (outside the lens model's range)");
  }

  std::vector<PoseBlock> poses(problem.keyframes.size());
  for (size_t k = 0; k < poses.size(); ++k)
    poses[k] = to_block(problem.keyframes[k].right_from_model);
  std::vector<PointBlock> points(problem.points.size());
  for (size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) points[i][c] = problem.points[i].X_model[c];

  // One loss object shared by every residual block, owned here.
  const std::unique_ptr<ceres::LossFunction> loss = make_loss(options_);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem cp(problem_options);
  const cv::Matx33d identity = cv::Matx33d::eye();
  const cv::Vec3d zero(0, 0, 0);
  for (int j = 0; j < n_obs; ++j) {
    if (!layout.observation_used[j]) continue;
    const BaObservation& o = problem.observations[j];
    const bool left = o.camera == Camera::kLeft;
    // eq. 5.21: right camera X_right = R X + t; left camera through the rig, X_left = R_rig
    // X_right + T_rig (eq. 5.14).
    cp.AddResidualBlock(
        BaReprojectionError::Create(observed[j], intrinsics(problem.rig, o.camera).K,
                                    left ? problem.rig.R : identity, left ? problem.rig.T : zero),
        loss.get(), poses[layout.observation_keyframe[j]].data(),
        points[layout.observation_point[j]].data());
  }

  // Gauge (§5.4.2): fixed keyframes (the creation one) and fixed points are constants; the
  // calibrated rig, never a variable, fixes the scale through the baseline.
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!cp.HasParameterBlock(points[i].data())) continue;
    if (!layout.point_free[i]) cp.SetParameterBlockConstant(points[i].data());
    ordering->AddElementToGroup(points[i].data(), 0);  // eliminated first (Schur)
  }
  for (size_t k = 0; k < poses.size(); ++k) {
    if (!cp.HasParameterBlock(poses[k].data())) continue;
    if (!layout.keyframe_free[k]) cp.SetParameterBlockConstant(poses[k].data());
    ordering->AddElementToGroup(poses[k].data(), 1);
  }

  ceres::Solver::Options so = solver_options(layout);
  if (so.linear_solver_type == ceres::DENSE_SCHUR || so.linear_solver_type == ceres::SPARSE_SCHUR)
    so.linear_solver_ordering = ordering;
  std::string invalid;
  if (!so.IsValid(&invalid)) return Status::Error("BundleAdjuster (Ceres): " + invalid);

  ceres::Solver::Summary summary;
  ceres::Solve(so, &cp, &summary);

  BaResult r;
  r.termination = termination_of(summary.termination_type);
  r.message = summary.message;
  // summary.iterations holds iteration 0 (the initial evaluation) too.
  r.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  r.points = problem.points;
  r.keyframes = problem.keyframes;
  r.point_optimised = layout.point_free;
  r.keyframe_optimised = layout.keyframe_free;
  bool finite = true;
  for (const PoseBlock& b : poses)
    for (double v : b) finite = finite && std::isfinite(v);
  for (const PointBlock& b : points)
    for (double v : b) finite = finite && std::isfinite(v);
  if (!finite && r.termination != BaTermination::kFailed) {
    r.termination = BaTermination::kFailed;
    r.message = "non-finite parameters after the solve (" + r.message + ")";
  }
  if (r.termination != BaTermination::kFailed) {
    // Constants are copied from the problem, not converted back from angle-axis, so a fixed
    // keyframe is bit-for-bit unchanged.
    for (size_t i = 0; i < points.size(); ++i)
      if (layout.point_free[i])
        r.points[i].X_model = cv::Vec3d(points[i][0], points[i][1], points[i][2]);
    for (size_t k = 0; k < poses.size(); ++k)
      if (layout.keyframe_free[k]) r.keyframes[k].right_from_model = from_block(poses[k]);
  } else {
    r.point_optimised.assign(points.size(), 0);
    r.keyframe_optimised.assign(poses.size(), 0);
  }
  fill_report(problem, layout, &r);
  *result = std::move(r);
  return Status::Ok();
}

}  // namespace

Status make_ceres_bundle_adjuster(const BaOptions& options, std::unique_ptr<BundleAdjuster>* out) {
  if (!out) return Status::Error("make_ceres_bundle_adjuster: null output");
  out->reset();
  if (Status s = options.Check(); !s.ok()) return s;
  if (options.linear_solver == BaLinearSolver::kSparseSchur && !sparse_available())
    return Status::Error("BaOptions: kSparseSchur needs Ceres built with Eigen sparse support");
  *out = std::make_unique<CeresBundleAdjuster>(options);
  return Status::Ok();
}

}  // namespace gazeflow
