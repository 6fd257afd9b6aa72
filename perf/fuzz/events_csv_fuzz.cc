// libFuzzer target for events.csv: read_events_csv.
// What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(events_csv)
