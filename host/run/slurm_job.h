// `gazeflow slurm`: a Slurm job array over a manifest, each task a resumable `gazeflow batch`
// over its share of the sessions (docs/scaling.md). Files under ROOT/slurm/:
//   manifest.txt   the sessions, absolute, in order (globs expanded once, at writing): a
//                  resolved session list (host/run/manifest.h), read back literally
//   job.sbatch     the array script (sbatch job.sbatch, or gazeflow slurm --submit)
//   job.json       sessions, tasks, per-task count: what --collect reads
//   batch-<i>.json, task-<i>.log   each task's batch.json and output
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "host/io/quote.h"

namespace gazeflow {

struct SlurmJobSpec {
  std::string gazeflow;              // absolute path of the binary the tasks run
  std::string root;                  // ROOT (made absolute)
  std::vector<std::string> sessions;  // absolute
  int sessions_per_task = 1;
  std::string partition;             // "" = the cluster's default
  int cpus_per_task = 2;
  std::string time_limit;            // --time, "" = the partition's
  std::vector<std::string> batch_args;  // run options passed on to each task's batch
};

// Single-quoted for sh: quote::shell (host/io/quote.h), kept under this name for its callers.
inline std::string shell_quote(const std::string& s) { return quote::shell(s); }

// Whether `spec` can be written as a job: ROOT, --partition and --time go into #SBATCH
// lines, which cannot be quoted (quote::sbatch_value), so a control character, whitespace,
// a quote, '#' (and in ROOT a '%') is refused; sessions must be absolute paths; the counts
// >= 1. The error names the option and shows the value C-escaped, on one line. `gazeflow
// slurm` checks this before it writes anything and exits 2 on an error (a usage error).
Status check_slurm_spec(const SlurmJobSpec& spec);

// The sbatch script's text (after check_slurm_spec, whose error it returns).
Status slurm_script(const SlurmJobSpec& spec, int tasks, std::string* script);

// Checks `spec` (check_slurm_spec: nothing is written when it fails), then writes
// ROOT/slurm/{manifest.txt, job.sbatch, job.json} (atomically); *script gets the script's path
// and *tasks the array size.
Status write_slurm_job(const SlurmJobSpec& spec, std::string* script, int* tasks);

// Runs `sbatch --parsable SCRIPT` and returns the job id; the error carries sbatch's message.
Status submit_slurm_job(const std::string& script, std::string* job_id);

}  // namespace gazeflow
