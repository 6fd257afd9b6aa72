// `gazeflow eval`: scores OUT/poses.csv against SESSION/truth.csv, relative to the model
// creation frame in OUT/summary.json, and writes OUT/eval.json (docs/evaluation.md).
#pragma once
#include <string>
#include <vector>

#include "host/eval/eval_report.h"
#include "host/io/poses_csv.h"
#include "host/io/truth_csv.h"
#include "base/status.h"

namespace gazeflow {

// File names used in the errors of evaluate_rows().
struct EvalSources {
  std::string truth = "truth.csv", poses = "poses.csv", summary = "summary.json";
};

// Scores rows in memory. Rows are matched by frame index; frames on one side only are
// counted, not fatal. init_frame < 0 means no model was created: every truth frame counts
// as failed. Errors only when init_frame >= 0 has no truth row or a frame index repeats
// (the rotation reference or the match would be ambiguous).
Status evaluate_rows(const std::vector<TruthRow>& truth, const std::vector<PoseRow>& poses,
                     int init_frame, const EvalOptions& options, EvalReport* report,
                     const EvalSources& sources = {});

// Reads init_frame from a summary.json document ("init_frame": integer, or null / negative
// when the pipeline never created a model -> -1).
Status read_init_frame(const std::string& summary_path, int* init_frame);

// Reads SESSION/truth.csv, OUT/poses.csv and OUT/summary.json, scores them and writes
// OUT/eval.json atomically. Errors name the file and the problem; scores never fail.
Status evaluate(const std::string& session_dir, const std::string& out_dir, EvalReport* report,
                const EvalOptions& options = {});

}  // namespace gazeflow
