// libFuzzer target for zones.yml: load_zones (cv::FileStorage).
// What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(zones_yaml)
