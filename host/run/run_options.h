// Options shared by `gazeflow run` and `gazeflow batch`, parsed from option strings and
// mapped onto the kernel set, the session graph and TrackerOptions.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/task_timeline.h"
#include "engine/pipeline/face_tracker.h"
#include "graph/session_graph.h"
#include "kernels/backend.h"

namespace gazeflow {

struct RunOptions {
  Backend backend = Backend::kAuto;
  PoseSolver pose_solver = PoseSolver::kLm;  // TrackerOptions::pose.camera.solver
  int max_frames = -1;                       // frames per session (-1: all)
  uint32_t seed = 1;                         // TrackerOptions::seed (RANSAC, cylinder fit)
  int in_flight = 4;                         // SessionGraphOptions::in_flight
  int jobs = 0;                              // sessions at once (batch -j); 0 = default
  // The model-correction stages (for ablations): TrackerOptions::reregister.policy,
  // extension.enabled, ba.enabled.
  ReregisterPolicy reregister = ReregisterPolicy::kMixedView;
  bool extension = true;
  bool bundle_adjustment = true;
  bool gaze = true;  // chapter 6: eyes, gaze, zones and the distraction analytics
  // --tasks FILE: the task timeline of every session's analytics. parse_run_options only
  // records the path; load_run_tasks reads it into `tasks`.
  std::string tasks_file;
  std::vector<TaskInterval> tasks;
  std::string tasks_hash;  // of the file's bytes, for summary.json's "options"
  // --allow-gaps: frames missing in a session folder become rows with success = 0 instead
  // of an error (docs/guarantees.md).
  bool allow_gaps = false;
  // --export openface: OUT/openface.csv beside poses.csv (docs/openface.md).
  bool export_openface = false;

  Status Check() const;
};

// The option names (without "--") parse_run_options reads: with a value, and flags.
const std::vector<std::string>& run_option_names();
const std::vector<std::string>& run_flag_names();

// Fills `out` from `get(name)` (the value given for --name, or nullopt; "" for a flag that
// is set); the error names the option and the bad value (a usage error).
Status parse_run_options(const std::function<std::optional<std::string>(const std::string&)>& get,
                         RunOptions* out);

// Reads o->tasks_file (when set) into o->tasks; the error names the file and line (bad input).
Status load_run_tasks(RunOptions* o);

const char* pose_solver_name(PoseSolver s);

// GAZEFLOW_CASCADE_DIR, when set, is where the Viola-Jones cascades are read from instead of
// opencv-data's /usr/share/opencv4/haarcascades.
TrackerOptions tracker_options(const RunOptions& o);
SessionGraphOptions graph_options(const RunOptions& o, int sessions);

}  // namespace gazeflow
