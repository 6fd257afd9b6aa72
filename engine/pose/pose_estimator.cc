// RANSAC + POSIT/LM pose of one camera and its inlier refinement (§5.3.1-5.3.3).
#include "engine/pose/pose_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazeflow {
namespace {
// Plain Euclidean distance: std::hypot's overflow care costs ~10% of a hypothesis here.
double distance(const cv::Point2d& a, const cv::Point2d& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}
}  // namespace

Status CameraPoseOptions::Check() const {
  for (const Status& s : {ransac.Check(), sample_posit.Check(), posit.Check(), sample_lm.Check(),
                          final_lm.Check()})
    if (!s.ok()) return s;
  if (final_rounds < 0) return Status::Error("CameraPoseOptions: final_rounds must be >= 0");
  return Status::Ok();
}

bool PnpEstimator::Estimate(const std::vector<X_t>& X, const std::vector<Y_t>& x,
                            M_t* cam_from_model) const {
  if (options_.solver == PoseSolver::kPosit)
    return posit(X, x, options_.sample_posit, cam_from_model);
  // kLm: LM from the predicted pose, or from POSIT on the same sample.
  Pose init;
  if (predicted_) {
    init = *predicted_;
  } else if (!posit(X, x, options_.sample_posit, &init)) {
    return false;
  }
  if (!refine_pose_lm(X, x, focal_px_, options_.sample_lm, &init)) return false;
  *cam_from_model = init;
  return true;
}

void PnpEstimator::Residuals(const std::vector<X_t>& X, const std::vector<Y_t>& x,
                             const M_t& cam_from_model, std::vector<double>* residuals) const {
  residuals->resize(X.size());
  for (size_t i = 0; i < X.size(); ++i) {
    cv::Point2d p;
    (*residuals)[i] = project_normalized(cam_from_model, X[i], &p)
                          ? focal_px_ * distance(p, x[i])
                          : std::numeric_limits<double>::infinity();
  }
}

double mean_reprojection_px(const CameraObservations& obs, const Pose& cam_from_model,
                            const std::vector<char>& mask) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < obs.model_points.size() && i < mask.size(); ++i) {
    if (!mask[i]) continue;
    cv::Point2d p;
    if (!project_normalized(cam_from_model, obs.model_points[i], &p))
      return std::numeric_limits<double>::infinity();
    sum += obs.focal_px *
           distance(p, obs.normalized_points[i]);
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

namespace {

// Inlier mask and count of a pose under the RANSAC threshold.
int classify(const PnpEstimator& est, const CameraObservations& obs, const Pose& pose,
             double threshold, std::vector<double>* residuals, std::vector<char>* mask) {
  est.Residuals(obs.model_points, obs.normalized_points, pose, residuals);
  mask->assign(residuals->size(), 0);
  int n = 0;
  for (size_t i = 0; i < residuals->size(); ++i)
    if ((*residuals)[i] <= threshold) (*mask)[i] = 1, ++n;
  return n;
}

// Refinement on the inliers with the selected solver.
bool refine(const CameraObservations& obs, const std::vector<char>& mask,
            const CameraPoseOptions& options, Pose* pose) {
  if (options.solver == PoseSolver::kLm)
    return refine_pose_lm(obs.model_points, obs.normalized_points, obs.focal_px,
                          options.final_lm, pose, nullptr, &mask);
  std::vector<cv::Point3d> X;
  std::vector<cv::Point2d> x;
  for (size_t i = 0; i < mask.size(); ++i) {
    if (!mask[i]) continue;
    X.push_back(obs.model_points[i]);
    x.push_back(obs.normalized_points[i]);
  }
  return posit(X, x, options.posit, pose);
}

}  // namespace

CameraPoseResult estimate_camera_pose(const CameraObservations& obs,
                                      const CameraPoseOptions& options, std::mt19937& rng,
                                      const Pose* predicted) {
  CameraPoseResult result;
  const int n = static_cast<int>(obs.model_points.size());
  result.num_points = n;
  result.inlier_mask.assign(n, 0);
  if (obs.normalized_points.size() != obs.model_points.size() || !(obs.focal_px > 0))
    return result;

  const PnpEstimator est(options, obs.focal_px, predicted);
  RansacReport<Pose> rep = ransac(est, obs.model_points, obs.normalized_points, options.ransac, rng);
  result.ransac_iterations = rep.num_iterations;
  if (!rep.success) return result;

  Pose pose = rep.model;
  std::vector<char> mask = rep.inlier_mask;
  int inliers = rep.num_inliers;
  std::vector<double> residuals;
  std::vector<char> new_mask;
  for (int round = 0; round < options.final_rounds; ++round) {
    Pose refined = pose;
    if (!refine(obs, mask, options, &refined)) break;
    const int refined_inliers =
        classify(est, obs, refined, options.ransac.max_residual, &residuals, &new_mask);
    if (refined_inliers < inliers) break;  // never trade inliers for a lower residual
    pose = refined;
    inliers = refined_inliers;
    const bool changed = new_mask != mask;
    mask.swap(new_mask);
    if (!changed) break;
  }

  result.cam_from_model = pose;
  result.inlier_mask = mask;
  result.num_inliers = inliers;
  result.mean_reproj_px = mean_reprojection_px(obs, pose, mask);
  result.success = inliers >= std::max(options.ransac.min_inliers, PnpEstimator::kMinNumSamples);
  result.confidence =
      n > 0 ? std::clamp(static_cast<double>(inliers) / n *
                             (1.0 - result.mean_reproj_px / options.ransac.max_residual),
                         0.0, 1.0)
            : 0.0;
  return result;
}

}  // namespace gazeflow
