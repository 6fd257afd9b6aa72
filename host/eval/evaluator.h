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
// (the rotation reference or the match would be ambiguous). `frames`, when given, receives
// one EvalFrame per truth frame after init.
Status evaluate_rows(const std::vector<TruthRow>& truth, const std::vector<PoseRow>& poses,
                     int init_frame, const EvalOptions& options, EvalReport* report,
                     const EvalSources& sources = {}, std::vector<EvalFrame>* frames = nullptr);

// What evaluate() does but the writing: checks OUT against SESSION (check_run_summary, then
// the row count), reads SESSION/truth.csv and scores. `poses_read`: OUT/poses.csv when the
// caller has read it already (null: read here); `frames`: the per-frame trace, if wanted.
Status score_run_output(const std::string& session_dir, const std::string& out_dir,
                        const EvalOptions& options, const std::vector<PoseRow>* poses_read,
                        EvalReport* report, std::vector<EvalFrame>* frames = nullptr);

// Checks OUT (check_run_summary: complete, made from SESSION's input, as many rows as
// frames), reads SESSION/truth.csv and OUT/poses.csv, scores them and writes OUT/eval.json
// atomically. Errors name the file and the problem; scores never fail.
Status evaluate(const std::string& session_dir, const std::string& out_dir, EvalReport* report,
                const EvalOptions& options = {});

}  // namespace gazeflow
