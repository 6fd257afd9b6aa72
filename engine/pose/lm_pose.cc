// LM pose refinement: TinySolver over ReprojectionCost, relinearised around the result between
// IRLS rounds (Huber weights w = min(1, delta / |r|)).
#include "engine/pose/lm_pose.h"

#include <algorithm>
#include <cmath>

#include <ceres/tiny_solver.h>

namespace gazeflow {
namespace {

using Solver = ceres::TinySolver<ReprojectionCost>;

// Per-observation reprojection distance (px) of the residual vector, without the view weights
// (IRLS weights are 1 when this is called).
void distances(const ReprojectionCost& cost, const Eigen::VectorXd& r, std::vector<double>* d) {
  d->resize(cost.num_observations());
  for (int k = 0; k < cost.num_observations(); ++k) {
    const double w = cost.view_sqrt_weight(cost.observations()[k].view);
    (*d)[k] = std::sqrt(r[2 * k] * r[2 * k] + r[2 * k + 1] * r[2 * k + 1]) / (w > 0 ? w : 1);
  }
}

double rms(const std::vector<double>& d) {
  if (d.empty()) return 0;
  double s = 0;
  for (double v : d) s += v * v;
  return std::sqrt(s / d.size());
}

}  // namespace

Status LmPoseOptions::Check() const {
  auto fail = [](const char* what) { return Status::Error(std::string("LmPoseOptions: ") + what); };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0))
    return fail("tolerances must be >= 0");
  if (!(huber_px >= 0)) return fail("huber_px must be >= 0 (0 = plain least squares)");
  if (irls_rounds < 1) return fail("irls_rounds must be >= 1");
  return Status::Ok();
}

bool refine_pose_lm(const std::vector<PoseView>& views, const LmPoseOptions& options,
                    Pose* ref_from_model, LmPoseSummary* summary) {
  Pose pose = *ref_from_model;
  LmPoseSummary sum;
  const int rounds = options.huber_px > 0 ? options.irls_rounds : 1;
  std::vector<double> d;
  Eigen::VectorXd r;
  for (int round = 0; round < rounds; ++round) {
    ReprojectionCost cost(views, pose);
    const int m = cost.num_observations();
    if (m < 3) return false;  // 2m residuals must at least match the 6 parameters
    Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
    // Unweighted distances at the linearisation point (initial RMS, Huber weights); skipped
    // for the plain solves of RANSAC hypotheses, which ask for no summary.
    if (options.huber_px > 0 || (summary && round == 0)) {
      r.resize(2 * m);
      cost(x.data(), r.data(), nullptr);
      distances(cost, r, &d);
    }
    if (round == 0 && summary) {
      sum.initial_rms_px = rms(d);
      sum.num_observations = m;
    }
    if (options.huber_px > 0) {
      for (int k = 0; k < m; ++k)
        cost.observations()[k].sqrt_weight =
            d[k] <= options.huber_px ? 1.0 : std::sqrt(options.huber_px / d[k]);
    }
    Solver solver;
    solver.options.max_num_iterations = options.max_iterations;
    solver.options.function_tolerance = options.function_tolerance;
    solver.options.gradient_tolerance = options.gradient_tolerance;
    solver.options.parameter_tolerance = options.parameter_tolerance;
    const auto& s = solver.Solve(cost, &x);
    sum.iterations += std::max(s.iterations, 0);
    if (!x.allFinite()) return false;
    pose = cost.pose_at(x);
  }
  *ref_from_model = pose;
  if (!summary) return true;
  // Final unweighted RMS.
  ReprojectionCost cost(views, pose);
  r.resize(2 * cost.num_observations());
  const Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  cost(zero.data(), r.data(), nullptr);
  distances(cost, r, &d);
  sum.final_rms_px = rms(d);
  *summary = sum;
  return true;
}

bool refine_pose_lm(const std::vector<cv::Point3d>& model_points,
                    const std::vector<cv::Point2d>& normalized_points, double focal_px,
                    const LmPoseOptions& options, Pose* cam_from_model, LmPoseSummary* summary,
                    const std::vector<char>* mask) {
  PoseView view;
  view.focal_px = focal_px;
  view.model_points = &model_points;
  view.normalized_points = &normalized_points;
  view.mask = mask;
  return refine_pose_lm(std::vector<PoseView>{view}, options, cam_from_model, summary);
}

}  // namespace gazeflow
