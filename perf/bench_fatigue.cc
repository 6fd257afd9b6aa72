// The fatigue analytics' cost per frame: an hour of 30 fps samples (blinks, closures, nods,
// glances, head and eye motion; seeded) through DistractionMonitor with the fatigue measures
// on and off (docs/analytics.md "Fatigue"). JSON to GAZEFLOW_BENCH_JSON when set.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include "engine/analytics/distraction_monitor.h"
#include "host/io/atomic_file.h"
#include "host/io/json.h"

namespace gazeflow {
namespace {

constexpr double kFps = 30;
constexpr int kFrames = 3600 * 30;  // one hour

std::vector<GazeSample> make_samples() {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<GazeSample> out(kFrames);
  const char* zones[] = {"road_center", "road_center", "road_center", "mirror_left", "gps"};
  int zone = 0, zone_left = 0, closed_left = 0;
  for (int f = 0; f < kFrames; ++f) {
    GazeSample& g = out[f];
    g.frame = f;
    g.time_s = f / kFps;
    g.valid = g.face = true;
    if (zone_left-- <= 0) zone = static_cast<int>(u(rng) * 5), zone_left = 30 + static_cast<int>(u(rng) * 90);
    g.zone = zones[zone];
    if (closed_left <= 0 && u(rng) < 1.0 / 120) closed_left = u(rng) < 0.02 ? 60 : 5;  // blinks, a few closures
    g.closure = closed_left-- > 0 ? 0.95 : std::abs(0.05 * noise(rng));
    g.eye_open = 1 - g.closure;
    g.head_yaw_deg = 10 * std::sin(f / 90.0) + 0.3 * noise(rng);
    g.head_pitch_deg = 3 * std::sin(f / 200.0) + 0.3 * noise(rng);
    g.eye_yaw_deg = 5 * zone + 1.5 * noise(rng);
    g.eye_pitch_deg = 1.5 * noise(rng);
  }
  return out;
}

const std::vector<GazeSample>& samples() {
  static const std::vector<GazeSample> s = make_samples();
  return s;
}

double g_ns_per_frame[2] = {NAN, NAN};  // fatigue off, on

void bench_monitor(benchmark::State& state, bool fatigue) {
  AnalyticsOptions o;
  o.fatigue = fatigue;
  const std::vector<GazeSample>& in = samples();
  double seconds = 0;
  for (auto _ : state) {
    std::unique_ptr<DistractionMonitor> m;
    if (Status s = DistractionMonitor::Create(o, {}, &m); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    std::vector<Event> completed, onsets;
    const auto t0 = std::chrono::steady_clock::now();
    for (const GazeSample& g : in) {
      completed.clear(), onsets.clear();
      (void)m->add(g, &completed, &onsets);
    }
    m->finish(&completed);
    benchmark::DoNotOptimize(m->statistics());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  g_ns_per_frame[fatigue] = seconds / state.iterations() / in.size() * 1e9;
  state.counters["ns_per_frame"] = g_ns_per_frame[fatigue];
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) {
  using namespace gazeflow;
  benchmark::RegisterBenchmark("analytics/fatigue:off", bench_monitor, false)
      ->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("analytics/fatigue:on", bench_monitor, true)
      ->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  json::JsonWriter w;
  w.begin_object();
  w.key("frames").value(kFrames);
  w.key("ns_per_frame_fatigue_off").value(g_ns_per_frame[0]);
  w.key("ns_per_frame_fatigue_on").value(g_ns_per_frame[1]);
  w.key("fatigue_on_vs_off").value(g_ns_per_frame[1] / g_ns_per_frame[0]);
  w.end_object();
  std::printf("%s\n", w.str().c_str());
  if (const char* out = std::getenv("GAZEFLOW_BENCH_JSON"); out && *out) {
    if (Status s = write_file_atomic(out, w.str()); !s.ok())
      std::fprintf(stderr, "bench_fatigue: %s\n", s.message().c_str());
  }
  return 0;
}
