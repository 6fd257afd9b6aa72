// Where to search for a lost head (§1.5, docs/pipeline.md "Loss and recovery"): hypotheses of the
// pose, taken in a fixed cycle by lost-frame count so that offline results never depend on timing.
// The model is searched at every view it has textures for (its keyframes), nearest to where the
// head was lost first, so the rotation reference survives any loss it can come back from.
#pragma once
#include <vector>

#include "base/status.h"
#include "engine/model/face_model.h"
#include "engine/pose/pose.h"

namespace gazeflow {

struct ReacquisitionOptions {
  // Views (rotations) searched in turn while re-acquiring, at most ...
  int max_hypotheses = 8;
  // ... each at least this far (deg) from the others.
  double min_separation_deg = 10;

  Status Check() const;
};

// The hypotheses in search order: the last tracked pose, the creation pose (drivers return
// to look ahead from about where they sat), then the keyframe views nearest to the last
// pose, with the last tracked translation.
std::vector<Pose> reacquisition_hypotheses(const FaceModel& model, const Pose& last_tracked,
                                           const ReacquisitionOptions& options);

// The pose to search around on the lost_frames-th lost frame (1-based). While `short_loss`
// (the first lost frames: a blink, a hand passing) only the last and the creation pose
// alternate; afterwards the whole list is cycled.
Pose reacquisition_hypothesis(const FaceModel& model, const Pose& last_tracked, int lost_frames,
                              bool short_loss, const ReacquisitionOptions& options);

}  // namespace gazeflow
