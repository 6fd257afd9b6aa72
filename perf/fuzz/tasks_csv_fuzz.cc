// libFuzzer target for the task timeline of --tasks FILE: parse_task_timeline.
// What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(tasks_csv)
