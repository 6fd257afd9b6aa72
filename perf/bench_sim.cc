// Simulator speed: one stereo frame at the thesis resolution (1392x1040) on one core, for a
// still head, a turning head (motion blur sub-poses), driving, and talking (driving's motion
// plus the deformed face).
#include <benchmark/benchmark.h>

#include <memory>

#include <opencv2/core.hpp>

#include "host/sim/simulator.h"

namespace {

std::unique_ptr<gazeflow::Simulator> make(const char* scenario) {
  gazeflow::SimOptions o;
  o.scenario = scenario;
  std::unique_ptr<gazeflow::Simulator> sim;
  if (!gazeflow::Simulator::Create(o, &sim)) return nullptr;
  return sim;
}

void render_frames(benchmark::State& state, const char* scenario, int first, int last) {
  cv::setNumThreads(0);  // one core: OpenCV's own threads off
  auto sim = make(scenario);
  if (!sim) {
    state.SkipWithError("simulator creation failed");
    return;
  }
  cv::Mat l, r;
  gazeflow::TruthRow t;
  int f = first;
  for (auto _ : state) {
    sim->render(f, &l, &r, &t);
    benchmark::DoNotOptimize(l.data);
    f = f + 1 > last ? first : f + 1;
  }
}

void BM_StillFace(benchmark::State& s) { render_frames(s, "yaw_sweep", 0, 30); }
void BM_YawSweepTurning(benchmark::State& s) { render_frames(s, "yaw_sweep", 60, 200); }
void BM_FastTurns(benchmark::State& s) { render_frames(s, "fast", 40, 200); }
void BM_Driving(benchmark::State& s) { render_frames(s, "driving", 40, 400); }
void BM_Talking(benchmark::State& s) { render_frames(s, "talking", 40, 400); }

BENCHMARK(BM_StillFace)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_YawSweepTurning)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_FastTurns)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Driving)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Talking)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
