// FrameResult (pipeline) -> PoseRow (poses.csv, FORMATS.md): pose columns only when the frame
// has a pose; gaze, eye and zone columns stay empty until the gaze stage exists.
#pragma once
#include "engine/pipeline/frame_result.h"
#include "host/io/poses_csv.h"

namespace gazeflow {

PoseRow to_pose_row(const FrameResult& r);

}  // namespace gazeflow
