// FrameResult -> poses.csv row.
#include "host/run/pose_row.h"

namespace gazeflow {

PoseRow to_pose_row(const FrameResult& r) {
  PoseRow row;
  row.frame = r.frame;
  row.time_s = r.time_s;
  row.success = r.success;
  row.n_features = r.n_features;
  row.n_inliers = r.n_inliers;
  if (r.success) {
    row.confidence = r.confidence;
    row.yaw_deg = r.rotation.yaw_deg;
    row.pitch_deg = r.rotation.pitch_deg;
    row.roll_deg = r.rotation.roll_deg;
    row.tx_mm = r.translation_mm[0];
    row.ty_mm = r.translation_mm[1];
    row.tz_mm = r.translation_mm[2];
    row.reproj_px = r.reproj_px;
    const GazeResult& g = r.gaze;
    if (g.source != GazeSource::kNone) {
      for (int i = 0; i < 3; ++i) row.gaze_o[i] = g.ray.origin[i], row.gaze_d[i] = g.ray.dir[i];
      row.zone = g.zone_name;
      row.gaze_source = gaze_source_name(g.source);
      row.eye_yaw_deg = g.eye_yaw_deg;
      row.eye_pitch_deg = g.eye_pitch_deg;
    }
    row.eye_open_right = g.eye_open[0];
    row.eye_open_left = g.eye_open[1];
    row.closure_right = g.closure[0];
    row.closure_left = g.closure[1];
    row.closure = g.closure_combined;
  }
  return row;
}

}  // namespace gazeflow
