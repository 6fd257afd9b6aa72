// 6-DoF pose refinement by Levenberg-Marquardt on the reprojection error (§5.3.2, eq. 5.15-5.17)
// with ceres::TinySolver and the analytic Jacobian of ReprojectionCost.
//
// Optional Huber IRLS for the robust final refinement on RANSAC inliers; several views (cameras
// of a rigid rig) give the joint stereo refinement.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "engine/pose/pose.h"
#include "engine/pose/reprojection_cost.h"

namespace gazeflow {

struct LmPoseOptions {
  // LM iterations per solve.
  int max_iterations = 50;
  // Stop when an accepted step changes the cost (1/2 sum px^2) by less than this (absolute).
  double function_tolerance = 1e-12;
  // Stop when max |J^T f| falls below this.
  double gradient_tolerance = 1e-12;
  // Stop when |dx| <= parameter_tolerance * (|x| + parameter_tolerance).
  double parameter_tolerance = 1e-12;
  // Huber threshold (px) of the robust refinement; 0 = plain least squares.
  double huber_px = 0.0;
  // Reweighted solves when huber_px > 0.
  int irls_rounds = 3;

  Status Check() const;
};

struct LmPoseSummary {
  int iterations = 0;        // LM iterations, all solves together
  int num_observations = 0;  // 2D points used
  double initial_rms_px = 0;
  double final_rms_px = 0;   // unweighted RMS reprojection distance at the result
};

// Refines ref_from_model in place over every view's (masked) correspondences. Returns false
// with fewer than 3 observations or a non-finite result (the pose is then left unchanged).
bool refine_pose_lm(const std::vector<PoseView>& views, const LmPoseOptions& options,
                    Pose* ref_from_model, LmPoseSummary* summary = nullptr);

// One camera: cam_from_model from model points and their normalized image points.
bool refine_pose_lm(const std::vector<cv::Point3d>& model_points,
                    const std::vector<cv::Point2d>& normalized_points, double focal_px,
                    const LmPoseOptions& options, Pose* cam_from_model,
                    LmPoseSummary* summary = nullptr, const std::vector<char>* mask = nullptr);

}  // namespace gazeflow
