// Whether an output directory already holds the finished run of a session with given options,
// so that `gazeflow batch` can skip it (resumable batches, docs/guarantees.md).
#pragma once
#include <string>

#include "host/io/json.h"
#include "host/run/summary.h"

namespace gazeflow {

// True when OUT/summary.json is a finished run (neither interrupted nor stopped on an error)
// of SESSION's current input, recorded with these options, and poses.csv (and events.csv
// when the gaze stage ran) is there with the summary's row count. Otherwise false, with the
// reason in *why. *summary gets the parsed summary.json when true.
bool is_complete_output(const std::string& session_dir, const std::string& out_dir,
                        const RunOptionsRecord& options, std::string* why,
                        json::Value* summary);

// The "options" object summary.json records for `o`.
json::Value options_json(const RunOptionsRecord& o);

}  // namespace gazeflow
