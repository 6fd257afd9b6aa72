// What `gazeflow eval` (and any reader of an output directory) checks before it trusts OUT:
// a complete summary.json (written last by a run that was neither interrupted nor stopped by
// an error), made from SESSION's current input, with as many frames as poses.csv has rows
// (docs/guarantees.md).
#pragma once
#include <string>

#include "base/status.h"
#include "host/io/json.h"

namespace gazeflow {

struct RunOutputInfo {
  int init_frame = -1;  // -1: the run never created a model
  int frames = 0;       // rows poses.csv must have
};

// The numbers of a summary.json (`path`, for the message) that tools read back: frames,
// init_frame (-1 or null: no model), the counters and wall_s / fps, each within its range
// where present (docs/formats.md). "OUT/summary.json: 'frames' is 1e+300, not a frame count".
Status check_summary_numbers(const json::Value& summary, const std::string& path);
// Reads OUT/summary.json and checks it against SESSION, and its numbers as above; errors
// say what is wrong and that the run must be redone.
Status check_run_summary(const std::string& session_dir, const std::string& out_dir,
                         RunOutputInfo* info);
// The rows read from OUT/poses.csv against the summary's frame count.
Status check_pose_rows(const std::string& out_dir, const RunOutputInfo& info, size_t rows);

}  // namespace gazeflow
