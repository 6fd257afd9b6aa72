// libFuzzer target for frame images: read_grey_image (libpng for plain 8-bit PNG, cv::imdecode
// for the rest). What it checks: perf/fuzz/targets.h. Run: perf/fuzz/run.sh (docs/fuzzing.md).
#include "perf/fuzz/targets.h"

GAZEFLOW_FUZZ_TARGET(grey_image)
