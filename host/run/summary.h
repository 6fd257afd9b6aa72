// summary.json of a processed session (docs/formats.md "summary.json"): init_frame, frame counts,
// tracker statistics, backend and timings; with the gaze stage also the distraction
// statistics and the gaze counters (docs/formats.md).
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "base/status.h"
#include "engine/analytics/session_statistics.h"
#include "host/io/json.h"
#include "host/io/session_fingerprint.h"

namespace gazeflow {

// The "gaze" key: the ocular radius of the last frame that had a gaze, and frames per gaze
// source (indexed by GazeSource: none, eyes, held, head).
struct GazeSummary {
  bool has_gaze = false;
  double ocular_radius_mm = std::nan("");
  bool radius_converged = false;
  int frames_by_source[4] = {0, 0, 0, 0};
};

// The options a run was made with ("options": what decides the outputs, for telling a
// rerun with other options from a complete one).
struct RunOptionsRecord {
  std::string backend = "auto", pose = "lm", reregister = "mixed";
  int max_frames = -1, in_flight = 4;
  int64_t seed = 1;
  bool extension = true, ba = true, gaze = true, allow_gaps = false;
  std::string tasks_file, tasks_hash;  // --tasks and a hash of its bytes ("" without)
  std::string export_format;           // --export: "openface" or ""
};

struct RunSummary {
  std::string session;       // the input session directory
  SessionFingerprint input;  // "input": what the outputs were made from
  RunOptionsRecord options;  // "options"
  int init_frame = -1;       // frame of the first model creation; -1: no face was ever found
  int frames = 0;            // rows written to poses.csv
  int frames_with_pose = 0;  // rows with success = 1
  // Rows with a pose among the rows from init_frame on (NaN -> null when init_frame = -1).
  double success_rate_after_init = std::nan("");
  int models_built = 0, losses = 0, reacquired = 0;
  std::string backend, device, pose_solver;
  uint32_t seed = 1;
  int in_flight = 0;
  double wall_s = 0;  // first frame read to last row written
  double fps = 0;     // frames / wall_s
  std::string error;  // why the session stopped early; empty when it did not
  // "interrupted": the signal that stopped the run early (SIGINT / SIGTERM); empty if none.
  std::string interrupted;
  int missing_frames = 0;  // rows with success = 0 written for missing frames (--allow-gaps)
  // The model at the end (docs/pipeline.md): features, §5.4.1 extensions, and the §5.4.2
  // bundle adjustment — runs, keyframes, solver time (ms, all runs), last RMS (px), whether
  // it had stopped (the model stopped changing).
  int model_features = 0, extensions = 0;
  int ba_runs = 0, ba_keyframes = 0;
  double ba_solve_ms = 0, ba_last_rms_px = 0;
  bool ba_stopped = false;
  std::string reregister;  // mixed | step
  // Written as "statistics" and "gaze" when set (the gaze stage ran: --gaze on).
  std::optional<SessionStatistics> statistics;
  std::optional<GazeSummary> gaze;
};

std::string summary_json(const RunSummary& s);
// summary.json's "options" object, at w's position.
void write_options_json(json::JsonWriter& w, const RunOptionsRecord& o);
// Writes summary_json(s) to `path` atomically.
Status write_summary(const std::string& path, const RunSummary& s);

}  // namespace gazeflow
