// The per-session pose pipeline (thesis chapters 4-5, Fig. 5.1): the controller that runs
// its parts in order — model creation (model_initialiser), prediction (PosePredictor), the
// tracking jobs over the texture clusters (TextureBank), the robust pose (stereo_pose),
// re-registering (Reregisterer) — under the state machine (TrackingStateMachine).
// Split in two phases around the NCC kernel so that a graph can batch the kernel jobs of
// several sessions into one dispatch:
//
//   TrackRequest req;
//   Status s = tracker.prepare(frame, kernel, &req);  // may build the model itself
//   std::vector<NccResult> res(req.jobs.size());
//   kernel.run(req.images(frame), req.jobs, res);     // or batched with other sessions
//   FrameResult r;
//   s = tracker.finish(frame, kernel, req, res, &r);
//
// prepare/finish of one tracker must be called in frame order from one thread at a time. A
// Status error is an environment failure (kernel, atlas); a frame without a pose is data.
#pragma once
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "base/status.h"
#include "engine/gaze/eye_stage.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/model/model_extender.h"
#include "engine/pipeline/ba_scheduler.h"
#include "engine/pipeline/background_job.h"
#include "engine/pipeline/frame_result.h"
#include "engine/pipeline/model_initialiser.h"
#include "engine/pipeline/stereo_frame.h"
#include "engine/pipeline/tracker_options.h"
#include "engine/pipeline/tracking_state.h"
#include "engine/pose/pose.h"
#include "engine/pose/stereo_pose.h"
#include "engine/track/feature_health.h"
#include "engine/track/feature_usage.h"
#include "engine/track/pose_predictor.h"
#include "engine/track/reregisterer.h"
#include "engine/track/texture_bank.h"
#include "engine/track/tracked_features.h"
#include "kernels/ncc.h"
#include "kernels/projections.h"

namespace gazeflow {

// The NCC jobs a frame needs. Job images index {0: right, 1: left} of the frame.
struct TrackRequest {
  std::vector<NccJob> jobs;
  std::vector<TrackSlot> slots;  // slots[i] describes jobs[i], for the face's jobs
  std::vector<EyeSlot> eye_slots;  // the eye jobs (chapter 6) follow the face's in `jobs`
  bool reacquire = false;        // wide search after a loss
  bool seeded = false;           // searched at a face detection (detection_hypothesis.h)
  Pose predicted;                // the pose the windows were placed with (seeds LM)
  FrameResult ready;             // set when no kernel work is needed (searching, init frame)
  bool has_ready = false;
  // prepare's stage times and job counts; whoever runs the kernel adds kDecode and kNcc
  // before finish, which completes them into FrameResult::times.
  StageTimes times;
};

struct TrackerStats {
  int init_frame = -1;      // frame of the first model creation
  int models_built = 0;     // 1 + re-initialisations
  int losses = 0;           // tracking -> lost transitions
  int reacquired = 0;       // losses recovered with the same model (same rotation reference)
  int reacquired_at_detection = 0;  // of them, found where the detector put the face
  int frames = 0, frames_with_pose = 0;
  int extensions = 0;       // §5.4.1 extensions of the current model
  int features = 0;         // features of the current model
  int demoted = 0;          // of them, kept out of the pose by their residual history
  int dropped = 0;          // features dropped from the model after a long demotion
  int evicted = 0;          // extension features removed to keep the model's bound
  BaStats ba;               // §5.4.2 runs of the current model
  InitOutcome last_init = InitOutcome::kNoFace;  // why the last initialisation attempt ended
};

// What the last finish() saw, for tests and diagnostics.
struct FrameDiagnostics {
  TrackedFeatures tracked;  // correspondences per camera, demoted features included
  TrackedFeatures used;     // what the pose used: the demoted features left out
  StereoPoseResult pose;    // the robust pose (inlier masks per camera)
  bool extended = false;    // the model was extended at this frame
  ExtensionReport extension;
};

class FaceTracker {
 public:
  // With a projection kernel the tracker also runs the gaze stage (chapter 6, when
  // options.gaze.enabled); it must outlive the tracker. Without one, no gaze is reported.
  static Status Create(const StereoRig& rig, const TrackerOptions& options,
                       ProjectionKernel* projections, std::unique_ptr<FaceTracker>* out);
  static Status Create(const StereoRig& rig, const TrackerOptions& options,
                       std::unique_ptr<FaceTracker>* out) {
    return Create(rig, options, nullptr, out);
  }
  ~FaceTracker();

  Status prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* request);
  Status finish(const StereoFrame& frame, NccKernel& kernel, const TrackRequest& request,
                std::span<const NccResult> results, FrameResult* result);
  // Removes this tracker's textures from the kernel atlas.
  Status release(NccKernel& kernel);
  // Work submitted by the last finish() to run off the frame path (bundle adjustment); null
  // when none. If nobody runs it, the tracker does when it needs the result.
  std::shared_ptr<BackgroundJob> take_background_job() { return ba_->take_job(); }

  TrackerStats stats() const;
  TrackerState state() const { return state_.state(); }
  const FaceModel* model() const { return state_.has_model() ? &model_ : nullptr; }
  // The atlas side of the model's texture clusters (slots() = atlas textures it holds).
  const TextureBank& texture_bank() const { return bank_; }
  const FrameDiagnostics& diagnostics() const { return diagnostics_; }
  const EyeStage* eye_stage() const { return eyes_.get(); }

 private:
  FaceTracker(const StereoRig& rig, const TrackerOptions& options);
  // Tries to build a (new) model from this frame; *built says whether it did.
  Status try_initialise(const StereoFrame& frame, NccKernel& kernel, bool* built);
  // Past rebuild_after: the old model's pose hypothesis from this frame's face detections, if
  // it is still to be tried; *face_seen says whether both cameras showed a face at all.
  std::optional<Pose> old_model_seed(const StereoFrame& frame, bool* face_seen);
  // Jobs for every visible feature in both cameras around `pose`.
  Status add_jobs(const Pose& pose, int radius, NccKernel& kernel, TrackRequest* request);
  // §5.3 per-camera trust from how well each camera's textures match its view.
  void camera_weights(const TrackedFeatures& used, const Pose& pose, double w[2]) const;
  // After a tracked pose: re-registering, model extension and their atlas uploads.
  // `clock` charges its parts to their stages (StageTimes).
  Status update_model(const StereoFrame& frame, NccKernel& kernel, const StereoPoseResult& pose,
                      StageClock* clock);
  // Removes a feature from the model, the atlas and every per-feature record.
  Status remove_feature(int id, NccKernel& kernel);

  StereoRig rig_;
  TrackerOptions options_;
  std::unique_ptr<class FaceDetector> detector_;
  std::mt19937 rng_;
  FaceModel model_;
  TextureBank bank_;
  PosePredictor predictor_;
  Reregisterer reregisterer_;
  ModelExtender extender_;
  FeatureHealth health_;
  FeatureUsage usage_;
  int dropped_ = 0, evicted_ = 0;
  // Past rebuild_after: detector-seeded searches of the old model that failed (a new model
  // may replace it after options.state.old_model_tries), and those that found it.
  int seeded_failures_ = 0, seeded_found_ = 0;
  std::unique_ptr<BaScheduler> ba_;
  ProjectionKernel* projections_ = nullptr;
  std::unique_ptr<EyeStage> eyes_;  // null: no gaze
  TrackingStateMachine state_;
  FrameDiagnostics diagnostics_;
  int frames_ = 0, frames_with_pose_ = 0;
  InitOutcome last_init_ = InitOutcome::kNoFace;
};

}  // namespace gazeflow
