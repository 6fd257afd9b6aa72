// The tracker's state machine (§1.5, Fig. 5.1): initialising until a model exists, then
// tracking; a frame without a pose is lost, a loss that lasts is re-acquiring, and only a
// long re-acquisition lets a new model (a new rotation reference) replace the old one.
//
//   initialising --model built--> tracking --no pose--> lost --no pose x N--> re-acquiring
//        ^                          ^  ^                 |                       |
//        |                          |  +------pose-------+                       |
//        |                          +---------pose (same model: reacquired)------+
//        |                          +---------new model (after rebuild_after frames)
#pragma once
#include "base/status.h"
#include "engine/pipeline/frame_result.h"

namespace gazeflow {

struct TrackingStateOptions {
  // Lost frames after which the search becomes a re-acquisition over the model's views.
  int reacquire_after = 2;
  // Lost frames after which a new model may replace the old one (5 s at 30 fps: longer than
  // mirror or tachograph glances), built from the next frontal face.
  int rebuild_after = 150;
  // Past rebuild_after, frames with a face in both cameras at which the old model is first
  // searched for where the detector put it, at its views in turn (detection_hypothesis.h); a
  // new model replaces it only after this many such searches failed in a row (two rounds of
  // the reacquisition options' 8 views). 0: rebuild at the first detection.
  int old_model_tries = 16;

  Status Check() const;
};

struct TrackingCounters {
  int init_frame = -1;   // frame of the first model creation
  int models_built = 0;  // 1 + re-initialisations
  int losses = 0;        // tracking -> lost transitions
  int reacquired = 0;    // losses recovered with the same model (same rotation reference)
};

class TrackingStateMachine {
 public:
  explicit TrackingStateMachine(const TrackingStateOptions& options) : options_(options) {}

  TrackerState state() const { return state_; }
  // Consecutive frames without a pose (0 while tracking).
  int lost_frames() const { return lost_frames_; }
  const TrackingCounters& counters() const { return counters_; }

  // Should this frame try to build a model? Always while initialising; as a last resort
  // after rebuild_after lost frames (the old model keeps being searched meanwhile).
  bool wants_model() const;
  bool has_model() const { return state_ != TrackerState::kInitialising; }

  void model_built(int frame);
  void pose_found();
  void pose_missed();

 private:
  TrackingStateOptions options_;
  TrackerState state_ = TrackerState::kInitialising;
  int lost_frames_ = 0;
  TrackingCounters counters_;
};

}  // namespace gazeflow
