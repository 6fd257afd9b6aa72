// libFuzzer target for the generic CSV helpers: csv::split, csv::parse, csv::num.
// What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(csv)
