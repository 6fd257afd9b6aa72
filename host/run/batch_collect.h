// `gazeflow slurm --collect ROOT`: the tasks' batch-<i>.json merged into ROOT/batch.json, and
// ROOT/sessions.csv, one row per session with its accuracy-free statistics (docs/scaling.md).
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "host/run/batch_json.h"

namespace gazeflow {

// Every session of ROOT/slurm/manifest.txt, in order. "done" (or "no_face") only when ROOT/NAME
// is verified now to hold the finished run of the session's current input with the job's
// options (is_complete_output, the checks of `gazeflow eval`), whatever a task reported;
// "stale" when a task finished it but that no longer holds (input changed, output moved or
// cut); "failed" / "interrupted" as its task reported; else "missing" (its task was
// cancelled, failed before writing, or is still running). Writes both files atomically.
Status collect_slurm_batch(const std::string& root, std::vector<BatchEntry>* entries);

// sessions.csv's header: name,session,status,exit_code,frames,frames_with_pose,
// success_rate_after_init,duration_s,prc,eyes_off_road_s,blinks,blink_rate_per_min, then
// events_<kind> for every event kind (docs/formats.md).
std::string sessions_csv_header();

}  // namespace gazeflow
