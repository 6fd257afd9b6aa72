// The bundle-adjustment adapter of the tracker (§5.4.2): chooses keyframes by minimum pose
// change, snapshots the model into a BaProblem, runs the solver off the frame path as a
// BackgroundJob and swaps the corrected points and keyframe poses into the model.
//
// Determinism: a job submitted after frame k is applied at the prepare of frame
// k + apply_after_frames — waiting for it, or running it there, if it is not done — so
// offline results do not depend on timing; live mode (apply_when_ready) takes it as soon as
// it is done instead. BA stops once a run barely moves the model (the thesis stops it once
// the model is complete) and restarts after a model extension.
#pragma once
#include <memory>
#include <vector>

#include "base/status.h"
#include "engine/ba/bundle_adjuster.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pipeline/background_job.h"
#include "engine/pose/stereo_pose.h"
#include "engine/track/tracked_features.h"

namespace gazeflow {

struct BaScheduleOptions {
  bool enabled = true;
  // A tracked frame becomes a keyframe when its rotation is this far (deg) from every
  // keyframe's ("a minimum movement has been detected in the pose", §5.4.2) ...
  double keyframe_min_rotation_deg = 6;
  // ... and its pose is good: at least this many inliers, mean reprojection at most this.
  int keyframe_min_inliers = 20;
  double keyframe_max_reproj_px = 1.0;
  int max_keyframes = 60;  // beyond this, BA keeps what it has (extension keyframes still enter)
  // Offline: a job is applied this many frames after it was submitted.
  int apply_after_frames = 5;
  // Live: apply a job as soon as it is done (results then depend on timing).
  bool apply_when_ready = false;
  // The model has stopped changing once this many runs in a row moved no point more than
  // stop_correction_mm; BA then pauses until the next extension.
  double stop_correction_mm = 0.05;
  int quiet_runs_to_stop = 2;
  // Hold the creation model's points: they were triangulated from the creation pair, where
  // the features are their own textures' centres, while tracked observations at wider views
  // carry the texture-matching error; BA then places the extension points (which inherit
  // the pose error at extension, §5.4.1) and the keyframe poses around them.
  bool fix_creation_points = true;
  // Observations reprojecting worse than this after a run (px) leave their keyframe.
  double outlier_px = 3.0;
  BaOptions solver;

  Status Check() const;
};

struct BaStats {
  int runs = 0;             // jobs applied
  int keyframes = 0;        // keyframes of the model
  double solve_ms = 0;      // total solver time of the applied jobs (reported, never decided on)
  double last_rms_px = 0;   // final RMS of the last applied run
  double last_correction_mm = 0;  // its largest point correction
  bool stopped = false;     // the model has stopped changing
};

class BaScheduler {
 public:
  static Status Create(const StereoRig& rig, const BaScheduleOptions& options,
                       std::unique_ptr<BaScheduler>* out);
  ~BaScheduler();

  // A new model: forget jobs, counters and the stop.
  void reset();
  // After a tracked frame: the tracked inliers of a frame with a new view become a keyframe
  // (or join the extension keyframe of that frame, extension_keyframe >= 0, which restarts a
  // stopped BA), and a job is submitted when there are new keyframes and none is pending.
  void after_frame(int frame, const TrackedFeatures& tracked, const StereoPoseResult& pose,
                   int extension_keyframe, FaceModel* model);
  // Before frame `frame`: applies the pending job if it is due (offline) or done (live).
  Status apply_due(int frame, FaceModel* model, bool* applied);
  // The job submitted by the last after_frame, for a graph node to run; null when none.
  std::shared_ptr<BackgroundJob> take_job();

  const BaStats& stats() const { return stats_; }

 private:
  class Job;
  BaScheduler(const StereoRig& rig, const BaScheduleOptions& options,
              std::shared_ptr<BundleAdjuster> solver);
  void submit(int frame, const FaceModel& model);
  void apply(const Job& job, FaceModel* model);

  StereoRig rig_;
  BaScheduleOptions options_;
  std::shared_ptr<BundleAdjuster> solver_;  // shared with running jobs (stateless solve)
  std::shared_ptr<Job> pending_;
  std::shared_ptr<Job> handed_over_;  // submitted, not yet taken by take_job()
  bool dirty_ = false;  // keyframes changed since the last job was submitted
  int quiet_runs_ = 0;
  BaStats stats_;
};

}  // namespace gazeflow
