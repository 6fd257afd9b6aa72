// Per-feature residual history (docs/pipeline.md "Faces that move"): a feature whose tracked
// position keeps disagreeing with the pose the others give — an eye that follows the gaze, a mouth
// that talks, a brow that rises, a track that locked onto the wrong thing — is demoted: still
// tracked (so it can prove itself again), but kept out of the pose and of bundle adjustment. One
// frame's RANSAC verdict is not enough; the history decides. Long-demoted features are dropped from
// the model.
#pragma once
#include <vector>

#include "base/status.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pose/pose.h"
#include "engine/track/tracked_features.h"

namespace gazeflow {

struct FeatureHealthOptions {
  bool enabled = true;
  // Exponential smoothing over about this many frames in which the feature was tracked.
  double window_frames = 15;
  // No verdict before this many tracked frames.
  int min_frames = 10;
  // Demoted when the smoothed residual *vector* (per camera: an offset that persists in one
  // direction, which is what a feature moving against the skull produces, while tracking
  // noise averages out) exceeds this multiple of the frame's median residual (relative, so
  // that the wider tracking error at large turns and in motion blur demotes nobody) ...
  double max_relative_residual = 5.0;
  // ... or the feature is an outlier (beyond outlier_px, and beyond max_relative_residual
  // times the frame's median: motion blur moves every feature) in more than this fraction
  // of its frames.
  double outlier_px = 3.0;
  double max_outlier_rate = 0.7;
  // Features of deformable regions (eyes, brows, mouth, chin: FeatureRegion) are held to
  // limits this much tighter. Measured on the simulator: with rigid-region limits as tight
  // as these, demotions cost accuracy on rigid heads (fast turns, sweeps) more than they win
  // on talking ones; the region prior makes the difference.
  double deformable_factor = 0.4;
  // A demoted feature is reinstated once both measures are below this fraction of its limits.
  double reinstate_fraction = 0.5;
  // Only frames where the head yaw is within this (deg) of the feature's azimuth count: near
  // its occlusion limits every feature is seen at a grazing angle and tracked worse.
  double max_view_offset_deg = 40;
  // Demoted for this many consecutive frames in which it was tracked: dropped from the model.
  int drop_after_frames = 900;

  Status Check() const;
};

class FeatureHealth {
 public:
  FeatureHealth(const StereoRig& rig, const FeatureHealthOptions& options);

  void reset();  // a new model
  // After a tracked frame: every tracked observation's residual at the frame's pose.
  void update(const FaceModel& model, const TrackedFeatures& tracked, const Pose& right_from_model);
  // Demoted features are kept out of the pose and out of BA.
  bool demoted(int feature_id) const;
  int demoted_count() const;
  // Features demoted for drop_after_frames: the caller removes them from the model.
  std::vector<int> to_drop() const;
  void forget(int feature_id);  // a dropped feature

 private:
  struct History {
    int frames = 0;            // frames it was tracked in
    cv::Vec2d offset[2];       // smoothed residual vector / frame median, per camera
    double relative = 0;       // the larger |offset|
    double outlier_rate = 0;   // smoothed share of outlier frames
    bool demoted = false;
    int demoted_frames = 0;
  };
  History* history(int id);
  StereoRig rig_;
  FeatureHealthOptions options_;
  std::vector<History> by_id_;
};

}  // namespace gazeflow
