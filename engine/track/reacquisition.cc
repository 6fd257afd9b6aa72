// Re-acquisition hypotheses.
#include "engine/track/reacquisition.h"

namespace gazeflow {

Pose reacquisition_hypothesis(const FaceModel& model, const Pose& last_tracked, int lost_frames) {
  return lost_frames % 2 == 1 ? model.initial_pose() : last_tracked;
}

}  // namespace gazeflow
