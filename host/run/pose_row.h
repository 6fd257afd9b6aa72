// FrameResult (pipeline) -> PoseRow (poses.csv, docs/formats.md): pose and eye
// columns only when the frame has a pose, gaze and zone columns only when it also has a gaze.
#pragma once
#include "engine/pipeline/frame_result.h"
#include "host/io/poses_csv.h"

namespace gazeflow {

PoseRow to_pose_row(const FrameResult& r);

}  // namespace gazeflow
