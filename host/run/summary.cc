// summary.json writer.
#include "host/run/summary.h"

#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/run/statistics_json.h"

namespace gazeflow {

void write_options_json(json::JsonWriter& w, const RunOptionsRecord& o) {
  w.begin_object();
  w.key("backend").value(o.backend);
  w.key("pose").value(o.pose);
  w.key("max_frames").value(o.max_frames);
  w.key("seed").value(o.seed);
  w.key("in_flight").value(o.in_flight);
  w.key("reregister").value(o.reregister);
  w.key("extension").value(o.extension);
  w.key("ba").value(o.ba);
  w.key("gaze").value(o.gaze);
  w.key("allow_gaps").value(o.allow_gaps);
  w.key("tasks").value(o.tasks_file);
  w.key("tasks_hash").value(o.tasks_hash);
  w.key("export").value(o.export_format);
  w.end_object();
}

std::string summary_json(const RunSummary& s) {
  json::JsonWriter w;
  w.begin_object();
  w.key("session").value(s.session);
  w.key("input").begin_object();
  w.key("fingerprint").value(s.input.hash);
  w.key("rig_yml").value(s.input.rig_hash);
  w.key("files").value(s.input.files);
  w.key("bytes").value(s.input.bytes);
  w.end_object();
  write_options_json(w.key("options"), s.options);
  w.key("init_frame").value(s.init_frame);
  w.key("frames").value(s.frames);
  w.key("frames_with_pose").value(s.frames_with_pose);
  w.key("missing_frames").value(s.missing_frames);
  w.key("success_rate_after_init").value(s.success_rate_after_init);
  w.key("models_built").value(s.models_built);
  w.key("losses").value(s.losses);
  w.key("reacquired").value(s.reacquired);
  w.key("backend").value(s.backend);
  w.key("device").value(s.device);
  w.key("pose_solver").value(s.pose_solver);
  w.key("seed").value(static_cast<int64_t>(s.seed));
  w.key("in_flight").value(s.in_flight);
  w.key("wall_s").value(s.wall_s);
  w.key("fps").value(s.fps);
  w.key("model_features").value(s.model_features);
  w.key("extensions").value(s.extensions);
  w.key("ba_runs").value(s.ba_runs);
  w.key("ba_keyframes").value(s.ba_keyframes);
  w.key("ba_solve_ms").value(s.ba_solve_ms);
  w.key("ba_last_rms_px").value(s.ba_last_rms_px);
  w.key("ba_stopped").value(s.ba_stopped);
  w.key("reregister").value(s.reregister);
  if (s.statistics) {
    // The session's PERCLOS (P80 share, 0-1) at the top as well, the one fatigue figure
    // most readers look for; the windowed values and the rest are in statistics.fatigue.
    w.key("perclos").value(s.statistics->fatigue.perclos);
    write_statistics_json(w.key("statistics"), *s.statistics);
  }
  if (s.gaze) write_gaze_json(w.key("gaze"), *s.gaze);
  if (!s.error.empty()) w.key("error").value(s.error);
  if (!s.interrupted.empty()) w.key("interrupted").value(s.interrupted);
  w.end_object();
  return w.str();
}

Status write_summary(const std::string& path, const RunSummary& s) {
  return write_file_atomic(path, summary_json(s));
}

}  // namespace gazeflow
