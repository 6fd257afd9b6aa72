// The content fingerprint of a 10-minute session (18 000 stereo pairs at 30 fps, 36 000 PNG
// files): what reading and hashing every input file costs at the start of a run, at a batch's
// resume check and at `slurm --collect`. The frames are 45 rendered driving pairs, hard-linked
// over and over, so the session takes no disk space: the figure is the warm page-cache cost
// (XXH3 over bytes already in memory, plus the opens), not the disk's read speed.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "host/io/session_fingerprint.h"
#include "host/sim/simulator.h"

namespace {

namespace fs = std::filesystem;
using namespace gazeflow;

constexpr int kRendered = 45;             // distinct pairs rendered (the shortest session)
constexpr int kFrames = 10 * 60 * 30;     // a 10-minute session at 30 fps

std::string g_session;

bool make_session() {
  const fs::path tmp = fs::temp_directory_path() / ("gazeflow_bench_fp_" + std::to_string(::getpid()));
  const fs::path src = tmp / "rendered", dst = tmp / "session";
  SimOptions o;
  o.scenario = "driving";
  o.seconds = (kRendered + 0.5) / o.fps;
  std::fprintf(stderr, "rendering %d pairs, linking a %d-frame session...\n", kRendered, kFrames);
  if (!render_session(o, src.string()).ok()) return false;
  std::error_code ec;
  fs::create_directories(dst / "left", ec);
  fs::create_directories(dst / "right", ec);
  fs::copy_file(src / "rig.yml", dst / "rig.yml", ec);
  char from[32], to[32];
  for (int f = 0; f < kFrames && !ec; ++f) {
    std::snprintf(from, sizeof from, "%06d.png", f % kRendered);
    std::snprintf(to, sizeof to, "%06d.png", f);
    for (const char* cam : {"left", "right"}) fs::create_hard_link(src / cam / from, dst / cam / to, ec);
  }
  g_session = dst.string();
  return !ec;
}

void BM_Fingerprint10Min(benchmark::State& state) {
  if (g_session.empty() && !make_session()) {
    state.SkipWithError("could not build the session");
    return;
  }
  SessionFingerprint fp;
  for (auto _ : state) {
    if (!fingerprint_session(g_session, &fp).ok()) {
      state.SkipWithError("fingerprint failed");
      return;
    }
  }
  state.counters["files"] = fp.files;
  state.counters["GB"] = fp.bytes / 1e9;
  state.counters["GB_per_s"] = benchmark::Counter(static_cast<double>(fp.bytes),
                                                  benchmark::Counter::kIsIterationInvariantRate);
  // Against the session's own length: the share of a real-time run it adds.
  state.counters["session_s"] = kFrames / 30.0;
}

BENCHMARK(BM_Fingerprint10Min)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (!g_session.empty()) {
    std::error_code ec;
    fs::remove_all(fs::path(g_session).parent_path(), ec);
  }
  return 0;
}
