// Feature re-registering (§5.2, eq. 5.6-5.11): captures new textures of the model features
// as the head turns, so that tracking always has a texture seen from near the current view.
//
// Two policies:
// - kMixedView (the thesis): the cameras see a feature from directions theta_c apart
//   (eq. 5.11; theta_c from the rig's baseline and the head distance), so while the head
//   turns, one camera comes to see each feature as the other camera saw it when a texture
//   was captured. At that moment — the minimum over time of the summed view mismatch,
//   eq. 5.9-5.10 — that camera's tracking is as good as it gets, so the pose is, and both
//   cameras capture the views they have no texture for yet. Offsets no camera ever
//   anticipates (across the baseline, i.e. pitch: the cameras are side by side) get a
//   texture once they exceed theta_c / 2, and any view more than theta_c from every
//   texture gets one anyway.
// - kViewChange: a camera captures a texture whenever its view is more than
//   view_change_deg from every texture of the cluster (a fixed 10 deg step).
// Either way a texture is cut at the feature's model projection (not its tracked position,
// which would random-walk) and at most one is added per feature and frame.
#pragma once
#include <vector>

#include "base/status.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pipeline/stereo_frame.h"
#include "engine/pose/pose.h"

namespace gazeflow {

enum class ReregisterPolicy { kMixedView, kViewChange };

struct ReregisterOptions {
  ReregisterPolicy policy = ReregisterPolicy::kMixedView;
  // kMixedView: a mixed-view moment needs the summed mismatch (mean per feature, deg) below
  // this fraction of theta_c.
  double mixed_view_tolerance = 0.25;
  // kMixedView: the other camera anticipates only offsets along the baseline (the cameras
  // sit side by side); a view offset across it (pitch) beyond this fraction of theta_c gets
  // a texture at once, so that every texture serves +- theta_c / 2 that way too. 0 = off
  // (across-baseline views then wait for a full theta_c).
  double across_baseline_fraction = 0.5;
  // kViewChange: the fixed step (deg).
  double view_change_deg = 10;
  // Only after a pose at least this confident ...
  double min_confidence = 0.5;
  // ... and while the head turns slower than this (deg per frame, from the pose to the
  // predicted next one): a texture cut in a fast turn holds motion blur and the pose error of
  // the turn, and every later frame that matches it inherits both. 0 = no limit (default:
  // at 3 deg it helped `fast` but left the mean over the other sessions level, pipeline.md).
  double max_capture_speed_deg = 0;
  int max_cluster = 8;  // textures per feature at most

  Status Check() const;
};

class Reregisterer {
 public:
  // patch_side: the textures' side, the largest tracking size.
  Reregisterer(const StereoRig& rig, const ReregisterOptions& options, int patch_side);

  // A new model: theta_c, the angle between the two camera centres seen from the model
  // centre at creation (eq. 5.11: ~15 deg for the thesis rig at 90 cm).
  void reset(const FaceModel& model);
  double theta_c_deg() const { return theta_c_deg_; }

  // Called after every tracked frame with its pose and the predicted pose of the next frame;
  // appends new textures to the clusters of `model` and lists the features whose cluster
  // grew. `mixed_view` (optional) says whether this frame was a mixed-view moment.
  void update(const StereoFrame& frame, const Pose& right_from_model, const Pose& next_predicted,
              double confidence, FaceModel* model, std::vector<int>* grown,
              bool* mixed_view = nullptr) const;

 private:
  // eq. 5.9 for tracking camera c at a pose: the mean over visible features of the angle
  // between c's view and the nearest texture the other camera captured (deg); -1 if none.
  double mixed_view_mismatch(const FaceModel& model, const Pose& pose, int c) const;
  StereoRig rig_;
  ReregisterOptions options_;
  int patch_side_;
  double theta_c_deg_ = 15;
};

}  // namespace gazeflow
