// Where to search for a lost head (§1.5): hypotheses of the pose, taken in a fixed cycle by
// lost-frame count so that offline results never depend on timing.
#pragma once
#include "engine/model/face_model.h"
#include "engine/pose/pose.h"

namespace gazeflow {

// The pose to search around on the lost_frames-th lost frame (1-based): alternately the
// creation pose (drivers return to look ahead from about where they sat, and finding the
// model there keeps its rotation reference) and the last tracked pose.
Pose reacquisition_hypothesis(const FaceModel& model, const Pose& last_tracked, int lost_frames);

}  // namespace gazeflow
