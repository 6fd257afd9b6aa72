// libFuzzer target for rig.yml: load_rig (cv::FileStorage) and check_rig.
// What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(rig_yaml)
