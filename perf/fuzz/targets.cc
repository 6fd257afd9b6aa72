// The fuzz targets' bodies, compiled once for all the fuzzers (see targets_impl.h).
#include "perf/fuzz/targets_impl.h"
