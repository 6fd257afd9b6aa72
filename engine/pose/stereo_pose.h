// Head pose from both cameras (§5.3.3): per-camera RANSAC poses in the right camera frame
// (eq. 5.14) merged by inlier counts (eq. 5.18-5.19), or one joint LM over both cameras' inliers.
//
// A camera with fewer than In_min inliers is dropped.
//
//   StereoPoseResult r = estimate_stereo_pose(rig, right_obs, left_obs, StereoPoseOptions{}, rng);
//   if (r.success) use(r.right_from_model);
#pragma once
#include <random>
#include <string>

#include "base/status.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/pose/lm_pose.h"
#include "engine/pose/pose.h"
#include "engine/pose/pose_estimator.h"

namespace gazeflow {

enum class StereoFusion {
  // eq. 5.18-5.19: inlier-weighted mean of the two per-camera poses.
  kInlierWeighted,
  // One LM over the inliers of both cameras through the known rigid rig, from the weighted
  // mean. Uses the stereo baseline for depth, which the per-camera poses cannot.
  kJointLm,
};

struct StereoPoseOptions {
  CameraPoseOptions camera;
  // In_min (eq. 5.18-5.19): a camera with fewer inliers is discarded. The thesis gives no
  // figure; 10 is its threshold of visible points for model extension (§5.4.1).
  int min_inliers = 10;
  StereoFusion fusion = StereoFusion::kInlierWeighted;
  // Joint refinement (kJointLm), Huber-weighted like the per-camera final refinement.
  LmPoseOptions joint_lm = [] {
    LmPoseOptions o;
    o.huber_px = 1.0;
    return o;
  }();
  // kJointLm: after the joint solve, observations beyond this many times the median inlier
  // residual (but never below adaptive_min_px) leave the solve, which is repeated once. The
  // fixed 3 px RANSAC threshold lets a mouth or an eye that moves 1-2 mm against the skull
  // stay an inlier at frontal views, where the rigid features agree within ~0.3 px; at wide
  // views or in blur, where every residual is larger, the gate widens with them. 0 = off.
  double adaptive_inlier_factor = 0;
  double adaptive_min_px = 1.0;

  Status Check() const;
};

struct StereoPoseResult {
  bool success = false;
  Pose right_from_model;       // the fused head pose, right camera frame
  CameraPoseResult right;      // right.cam_from_model = right_from_model of that camera alone
  CameraPoseResult left;       // left.cam_from_model = left_from_model of that camera alone
  bool used_right = false, used_left = false;
  int num_inliers = 0;         // over the cameras used
  double mean_reproj_px = 0;   // mean inlier reprojection of the fused pose, cameras used
  double confidence = 0;       // as CameraPoseResult::confidence, over the cameras used
};

// eq. 5.18-5.19: weighted mean of two right_from_model poses, rotation projected back on SO(3).
// Each camera weighs by its OWN inlier count (see docs/pose.md on the printed equation).
Pose fuse_poses(const Pose& right_from_model_r, int inliers_r, const Pose& right_from_model_l,
                int inliers_l);

// A camera with no observations is simply not used (one-camera tracking, §5.3).
// camera_weights (optional, {right, left}): relative trust of each camera in the joint LM
// (kJointLm), e.g. to estimate the pose mainly from the camera that tracks with well-matched
// textures while the head turns (§5.3).
StereoPoseResult estimate_stereo_pose(const StereoRig& rig, const CameraObservations& right,
                                      const CameraObservations& left,
                                      const StereoPoseOptions& options, std::mt19937& rng,
                                      const Pose* predicted_right_from_model = nullptr,
                                      const double* camera_weights = nullptr);

}  // namespace gazeflow
