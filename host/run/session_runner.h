// Runs session directories through one SessionGraph (the `run` and `batch` commands): opens
// each session, writes OUT/poses.csv (and with the gaze stage OUT/events.csv) row by row and
// OUT/summary.json at its end, and says per session how it ended (exit code and message).
//
//   KernelSet kernels;  make_kernel_set({options.backend}, &kernels);
//   std::vector<SessionReport> reports;
//   Status s = run_sessions({{"sessions/a", "out/a"}}, options, kernels, &progress, &reports, &stats);
#pragma once
#include <string>
#include <vector>

#include "graph/kernel_batcher.h"
#include "host/run/progress_line.h"
#include "host/run/run_options.h"
#include "host/run/summary.h"
#include "kernels/kernel_set.h"
#include "base/status.h"

namespace gazeflow {

// Exit codes of `gazeflow run` (and per session of `gazeflow batch`); docs/graph.md.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;  // unreadable session / rig.yml, read or write error
inline constexpr int kExitUsage = 2;
inline constexpr int kExitNoFace = 3;    // the session ended without ever finding a face
// SIGINT / SIGTERM stopped the run (128 + signal): summary.json has "interrupted".
inline constexpr int kExitInterrupted = 130, kExitTerminated = 143;

// The worse of two exit codes: interrupted (130, 143) > usage (2) > bad input (1) > no face
// (3) > ok (0).
int worse_exit(int a, int b);

struct SessionJob {
  std::string session_dir;
  std::string out_dir;
  // Where a finished run (exit 0 or 3) is moved at its end, replacing what is there; empty:
  // out_dir is final. `batch` writes into ROOT/.partial/NAME, so ROOT/NAME only ever holds
  // finished runs.
  std::string final_dir;
};

struct SessionReport {
  std::string session_dir, out_dir;
  int exit_code = kExitOk;
  std::string message;     // one line when exit_code != 0
  bool summary_written = false;
  RunSummary summary;      // what summary.json holds (when the session ran)
};

// summary.json's "options" for these run options.
RunOptionsRecord options_record(const RunOptions& o);

class SessionOutput;
// The summary.json fields that come from the tracker, the output and the options (not the
// session's name, timing or end).
void fill_tracking_summary(const TrackerStats& st, const SessionOutput& output,
                           const RunOptions& options, const KernelSet& kernels, RunSummary* sum);

// Opens every session (a session that cannot be opened gets exit code 1 and does not run),
// runs the others together in one graph (options.jobs at a time), then writes each one's
// summary.json. An error only when the graph itself failed.
Status run_sessions(const std::vector<SessionJob>& jobs, const RunOptions& options,
                    KernelSet& kernels, ProgressLine* progress,
                    std::vector<SessionReport>* reports, BatchStats* batch_stats = nullptr);

}  // namespace gazeflow
