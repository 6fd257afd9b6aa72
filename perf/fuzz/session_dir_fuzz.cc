// libFuzzer target for the session directory lister: SessionReader::open on right/ and left/ folders.
// What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(session_dir)
