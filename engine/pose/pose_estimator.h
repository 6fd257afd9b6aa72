// Per-camera robust pose (§5.3.3, eq. 5.12-5.13 / 5.16-5.17): RANSAC over 2D-3D correspondences
// with 7-point samples solved by POSIT or LM, then a final refinement on all inliers.
//
//   CameraObservations obs{model_points, normalize_points(pixels, rig.right), focal_px(rig.right)};
//   std::mt19937 rng(seed);
//   CameraPoseResult r = estimate_camera_pose(obs, CameraPoseOptions{}, rng, &predicted);
//   if (r.success) use(r.cam_from_model, r.inlier_mask);
#pragma once
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "engine/pose/lm_pose.h"
#include "engine/pose/pose.h"
#include "engine/pose/posit.h"
#include "engine/pose/ransac.h"

namespace gazeflow {

enum class PoseSolver {
  kLm,     // §5.3.2: more accurate
  kPosit,  // §5.3.1: about twice as fast per hypothesis
};

// What one camera sees: the visible model points (nu_t, mm, model frame) and their tracked
// image positions, undistorted and normalized (normalize_points), plus the pixel scale.
struct CameraObservations {
  std::vector<cv::Point3d> model_points;
  std::vector<cv::Point2d> normalized_points;
  double focal_px = 1.0;
};

struct CameraPoseOptions {
  PoseSolver solver = PoseSolver::kLm;
  // Hypothesis loop; max_residual is the reprojection inlier threshold in pixels.
  RansacOptions ransac;
  // POSIT on each 7-point sample (kPosit hypotheses, and the start of LM on a sample in kLm):
  // a hypothesis only has to sort inliers at a few pixels.
  PositOptions sample_posit = [] {
    PositOptions o;
    o.epsilon_tolerance = 1e-7;
    return o;
  }();
  // POSIT on all inliers (kPosit final refinement).
  PositOptions posit;
  // LM on each 7-point sample (kLm): few iterations, loose tolerance, hypotheses are cheap.
  LmPoseOptions sample_lm = [] {
    LmPoseOptions o;
    o.max_iterations = 10;
    o.function_tolerance = 1e-6;
    return o;
  }();
  // LM on all inliers (kLm), Huber-weighted so the inliers closest to the threshold count less.
  LmPoseOptions final_lm = [] {
    LmPoseOptions o;
    o.huber_px = 1.0;
    return o;
  }();
  // Refine on the inliers, re-classify, repeat while the inlier set changes (0 = keep the
  // RANSAC model). The refinement uses the selected solver: POSIT stays POSIT (thesis).
  int final_rounds = 2;

  Status Check() const;
};

struct CameraPoseResult {
  bool success = false;
  Pose cam_from_model;
  std::vector<char> inlier_mask;  // per input correspondence
  int num_points = 0;
  int num_inliers = 0;
  int ransac_iterations = 0;
  double mean_reproj_px = 0;  // mean inlier reprojection distance at cam_from_model
  // (inliers / points) * (1 - mean_reproj_px / threshold) in [0, 1]: the inlier distance sum
  // as pose uncertainty (§3.1).
  double confidence = 0;
};

// The RANSAC estimator (COLMAP shape, see ransac.h) for 2D-3D pose.
class PnpEstimator {
 public:
  using X_t = cv::Point3d;
  using Y_t = cv::Point2d;
  using M_t = Pose;
  static constexpr int kMinNumSamples = 7;  // §5.3.3: seven points per hypothesis

  // predicted (optional, not owned) replaces the POSIT initialisation of LM on each sample.
  PnpEstimator(const CameraPoseOptions& options, double focal_px, const Pose* predicted)
      : options_(options), focal_px_(focal_px), predicted_(predicted) {}

  bool Estimate(const std::vector<X_t>& X, const std::vector<Y_t>& x, M_t* cam_from_model) const;
  // Reprojection distance in pixels; +inf for points behind the camera.
  void Residuals(const std::vector<X_t>& X, const std::vector<Y_t>& x, const M_t& cam_from_model,
                 std::vector<double>* residuals) const;

 private:
  const CameraPoseOptions& options_;
  double focal_px_;
  const Pose* predicted_;
};

// Robust pose of one camera; predicted_cam_from_model (optional) seeds LM hypotheses.
CameraPoseResult estimate_camera_pose(const CameraObservations& observations,
                                      const CameraPoseOptions& options, std::mt19937& rng,
                                      const Pose* predicted_cam_from_model = nullptr);

// Mean reprojection distance (px) of the masked correspondences at a pose.
double mean_reprojection_px(const CameraObservations& observations, const Pose& cam_from_model,
                            const std::vector<char>& mask);

}  // namespace gazeflow
