// Transitions of the tracker's state machine.
#include "engine/pipeline/tracking_state.h"

namespace gazeflow {

Status TrackingStateOptions::Check() const {
  if (reacquire_after < 1) return Status::Error("tracking state: reacquire_after must be >= 1");
  if (rebuild_after < reacquire_after)
    return Status::Error("tracking state: rebuild_after must be >= reacquire_after");
  if (old_model_tries < 0) return Status::Error("tracking state: old_model_tries must be >= 0");
  return Status::Ok();
}

bool TrackingStateMachine::wants_model() const {
  return state_ == TrackerState::kInitialising ||
         (state_ == TrackerState::kReacquiring && lost_frames_ > options_.rebuild_after);
}

void TrackingStateMachine::model_built(int frame) {
  if (counters_.init_frame < 0) counters_.init_frame = frame;
  ++counters_.models_built;
  state_ = TrackerState::kTracking;
  lost_frames_ = 0;
}

void TrackingStateMachine::pose_found() {
  if (state_ == TrackerState::kLost || state_ == TrackerState::kReacquiring) ++counters_.reacquired;
  state_ = TrackerState::kTracking;
  lost_frames_ = 0;
}

void TrackingStateMachine::pose_missed() {
  if (state_ == TrackerState::kInitialising) return;
  if (state_ == TrackerState::kTracking) ++counters_.losses;
  ++lost_frames_;
  state_ = lost_frames_ > options_.reacquire_after ? TrackerState::kReacquiring : TrackerState::kLost;
}

}  // namespace gazeflow
