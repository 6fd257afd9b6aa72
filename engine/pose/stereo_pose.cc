// Two-camera fusion of §5.3.3 (eq. 5.14, 5.18-5.19) and the optional joint stereo LM.
#include "engine/pose/stereo_pose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gazeflow {

Status StereoPoseOptions::Check() const {
  if (Status s = camera.Check(); !s.ok()) return s;
  if (Status s = joint_lm.Check(); !s.ok()) return s;
  if (!(adaptive_inlier_factor >= 0) || !(adaptive_min_px > 0))
    return Status::Error("StereoPoseOptions: adaptive_inlier_factor must be >= 0, adaptive_min_px > 0");
  if (min_inliers < PnpEstimator::kMinNumSamples)
    return Status::Error("StereoPoseOptions: min_inliers must be >= 7 (the RANSAC sample size)");
  return Status::Ok();
}

Pose fuse_poses(const Pose& right_from_model_r, int inliers_r, const Pose& right_from_model_l,
                int inliers_l) {
  // The printed eq. 5.18-5.19 multiplies R_r by In_l and R_l by In_r, which would trust the
  // camera with fewer inliers more and contradicts the In_min rule next to it; we read it as a
  // swapped index and weigh each camera by its own inliers.
  const double total = static_cast<double>(inliers_r) + inliers_l;
  const double wr = total > 0 ? inliers_r / total : 0.5;
  const double wl = 1.0 - wr;
  Pose fused;
  fused.R = nearest_rotation(wr * right_from_model_r.R + wl * right_from_model_l.R);
  fused.t = wr * right_from_model_r.t + wl * right_from_model_l.t;
  return fused;
}

namespace {

// The adaptive gate of StereoPoseOptions::adaptive_inlier_factor on the joint solve.
void refine_gated(const StereoPoseOptions& o, std::vector<PoseView>* views, Pose* right_from_model) {
  std::vector<std::vector<double>> res(views->size());
  std::vector<double> inlier_res;
  for (size_t v = 0; v < views->size(); ++v) {
    const PoseView& pv = (*views)[v];
    const Pose cam_from_model = compose(pv.cam_from_ref, *right_from_model);
    for (size_t i = 0; i < pv.model_points->size(); ++i) {
      cv::Point2d x;
      const bool in_front = project_normalized(cam_from_model, (*pv.model_points)[i], &x);
      const double r = in_front ? pv.focal_px * cv::norm(x - (*pv.normalized_points)[i])
                                : std::numeric_limits<double>::infinity();
      res[v].push_back(r);
      if ((*pv.mask)[i]) inlier_res.push_back(r);
    }
  }
  if (static_cast<int>(inlier_res.size()) < o.min_inliers) return;
  std::nth_element(inlier_res.begin(), inlier_res.begin() + inlier_res.size() / 2, inlier_res.end());
  const double gate = std::max(o.adaptive_min_px, o.adaptive_inlier_factor * inlier_res[inlier_res.size() / 2]);
  std::vector<std::vector<char>> masks(views->size());
  int kept = 0;
  for (size_t v = 0; v < views->size(); ++v) {
    masks[v] = *(*views)[v].mask;
    for (size_t i = 0; i < masks[v].size(); ++i) {
      masks[v][i] = masks[v][i] && res[v][i] <= gate;
      kept += masks[v][i];
    }
  }
  if (kept < o.min_inliers) return;
  std::vector<PoseView> gated = *views;
  for (size_t v = 0; v < gated.size(); ++v) gated[v].mask = &masks[v];
  Pose p = *right_from_model;
  if (refine_pose_lm(gated, o.joint_lm, &p)) *right_from_model = p;
}

}  // namespace

StereoPoseResult estimate_stereo_pose(const StereoRig& rig, const CameraObservations& right,
                                      const CameraObservations& left,
                                      const StereoPoseOptions& options, std::mt19937& rng,
                                      const Pose* predicted_right_from_model,
                                      const double* camera_weights) {
  StereoPoseResult result;
  Pose predicted_left;
  if (predicted_right_from_model) predicted_left = to_left_camera(*predicted_right_from_model, rig);
  // Right first, then left: one rng, a fixed order, so the result is reproducible.
  result.right = estimate_camera_pose(right, options.camera, rng, predicted_right_from_model);
  result.left = estimate_camera_pose(left, options.camera, rng,
                                     predicted_right_from_model ? &predicted_left : nullptr);
  result.used_right = result.right.success && result.right.num_inliers >= options.min_inliers;
  result.used_left = result.left.success && result.left.num_inliers >= options.min_inliers;
  if (!result.used_right && !result.used_left) return result;

  const Pose left_in_right = to_right_camera(result.left.cam_from_model, rig);  // eq. 5.14
  if (result.used_right && result.used_left) {
    result.right_from_model = fuse_poses(result.right.cam_from_model, result.right.num_inliers,
                                         left_in_right, result.left.num_inliers);
  } else {
    result.right_from_model = result.used_right ? result.right.cam_from_model : left_in_right;
  }

  std::vector<PoseView> views;
  if (result.used_right) {
    views.push_back({Pose{}, right.focal_px, &right.model_points, &right.normalized_points,
                     &result.right.inlier_mask, camera_weights ? camera_weights[0] : 1.0});
  }
  if (result.used_left) {
    views.push_back({left_from_right(rig), left.focal_px, &left.model_points,
                     &left.normalized_points, &result.left.inlier_mask,
                     camera_weights ? camera_weights[1] : 1.0});
  }
  if (options.fusion == StereoFusion::kJointLm) {
    Pose joint = result.right_from_model;
    if (refine_pose_lm(views, options.joint_lm, &joint)) result.right_from_model = joint;
    if (options.adaptive_inlier_factor > 0) refine_gated(options, &views, &result.right_from_model);
  }

  // Quality of the fused pose over the inliers of the cameras used.
  double sum = 0;
  int points = 0;
  if (result.used_right) {
    sum += result.right.num_inliers *
           mean_reprojection_px(right, result.right_from_model, result.right.inlier_mask);
    result.num_inliers += result.right.num_inliers;
    points += result.right.num_points;
  }
  if (result.used_left) {
    sum += result.left.num_inliers * mean_reprojection_px(left,
                                                          to_left_camera(result.right_from_model, rig),
                                                          result.left.inlier_mask);
    result.num_inliers += result.left.num_inliers;
    points += result.left.num_points;
  }
  result.mean_reproj_px = sum / result.num_inliers;
  result.confidence = std::clamp(static_cast<double>(result.num_inliers) / points *
                                     (1.0 - result.mean_reproj_px /
                                                options.camera.ransac.max_residual),
                                 0.0, 1.0);
  result.success = true;
  return result;
}

}  // namespace gazeflow
