// `gazeflow slurm --collect ROOT`: the tasks' batch-<i>.json merged into ROOT/batch.json, and
// ROOT/sessions.csv, one row per session with its accuracy-free statistics (docs/scaling.md).
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "host/run/batch_json.h"

namespace gazeflow {

// Every session of ROOT/slurm/manifest.txt, in order: as its task reported it, or, where no
// task did, "done" when ROOT/NAME holds its finished run, else "missing" (its task was
// cancelled, failed before writing, or is still running). Writes both files atomically.
Status collect_slurm_batch(const std::string& root, std::vector<BatchEntry>* entries);

// sessions.csv's header: name,session,status,exit_code,frames,frames_with_pose,
// success_rate_after_init,duration_s,prc,eyes_off_road_s,blinks,blink_rate_per_min, then
// events_<kind> for every event kind (docs/formats.md).
std::string sessions_csv_header();

}  // namespace gazeflow
