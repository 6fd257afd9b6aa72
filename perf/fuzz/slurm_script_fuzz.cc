// libFuzzer target for the job-script writer of `gazeflow slurm` on a fuzzed spec.
// What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(slurm_script)
