// ROOT/batch.json of `gazeflow batch`: one entry per session (how it ended, frames, speed,
// error), written atomically at the batch's end (docs/formats.md "batch.json").
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "host/io/json.h"

namespace gazeflow {

struct BatchEntry {
  std::string name;     // ROOT/<name>
  std::string session;  // the input directory
  // done | skipped (complete already) | no_face | failed | interrupted | missing (Slurm
  // --collect: no task reported it)
  std::string status;
  int exit_code = 0;
  std::string output;   // where the outputs are: ROOT/<name>, or ROOT/.partial/<name>
  bool has_summary = false;  // the numbers below are summary.json's
  int frames = 0, frames_with_pose = 0, init_frame = -1;
  double wall_s = 0, fps = 0;
  std::string error;    // the one-line message when exit_code != 0
};

// "done", "no_face", "failed" or "interrupted" for a session's exit code.
std::string batch_status(int exit_code);

std::string batch_json(const std::vector<BatchEntry>& entries);
// One entry of a parsed batch.json's "sessions" array (absent keys stay at their defaults).
// A number out of its range (docs/formats.md) is an error starting with `where`, the file:
// "ROOT/batch.json: session 's1': 'frames' is 1e+300, not a frame count".
Status batch_entry_of(const json::Value& e, const std::string& where, BatchEntry* out);
// frames, frames_with_pose, init_frame, wall_s and fps (the keys summary.json and a
// batch.json entry share) into `e`, range-checked; sets has_summary when `frames` is there.
Status run_numbers_of(const json::Value& v, const std::string& where, BatchEntry* e);
// Reads ROOT/batch.json back; errors name the file.
Status read_batch_json(const std::string& path, std::vector<BatchEntry>* entries);
Status write_batch_json(const std::string& path, const std::vector<BatchEntry>& entries);
// Whether `path` may be (re)written as a batch.json: absent, or a regular file holding a JSON
// object with a "sessions" key (one we wrote). A file of the user's by that name is never
// overwritten (docs/guarantees.md); the error names it.
Status check_replaceable_batch_json(const std::string& path);

}  // namespace gazeflow
