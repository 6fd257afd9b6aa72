// The measured probe behind `--backend auto`: times one tracking-shaped NCC batch on the CPU
// and on a Vulkan device, once per machine and device (cached), so that auto picks the
// faster path where it runs. Backends give the same results (backend-equivalence tests), so
// the choice, though it depends on timing, changes only speed, never an output.
#pragma once
#include <string>

#include "base/status.h"
#include "kernels/ncc.h"

namespace gazeflow {

struct ProbeTiming {
  double cpu_ms = 0;     // median of the timed runs
  double vulkan_ms = 0;
  bool cached = false;   // read from the cache file, not measured now
};

// The batch of one tracked frame: 40 features x 2 cameras x 2 textures, sizes 21/41/61,
// 33x33 windows, on a synthetic 1392x1040 textured frame pair (deterministic). Loads its
// textures into `kernel`, runs it once to warm up (uploads, pipeline creation), then
// `runs` times; *ms is the median. The textures are removed again.
Status time_tracking_batch(NccKernel& kernel, int runs, double* ms);

// Where timings are cached: $XDG_CACHE_HOME/gazeflow/backend-probe.tsv, else
// $HOME/.cache/gazeflow/backend-probe.tsv; "" when neither is set.
std::string default_probe_cache_path();

// One line per key: key TAB cpu_ms TAB vulkan_ms. A missing or unreadable file, or no such
// key, reads as false (then the caller measures).
bool read_probe_cache(const std::string& path, const std::string& key, ProbeTiming* out);
// Replaces the key's line, keeping the others; written to a temporary file and renamed.
Status write_probe_cache(const std::string& path, const std::string& key, const ProbeTiming& t);

// This machine's CPU, as part of a cache key: model name and hardware threads.
std::string cpu_description();

}  // namespace gazeflow
