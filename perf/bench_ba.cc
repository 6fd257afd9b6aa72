// Bundle-adjustment benchmark (§5.4.2): solve time of the Ceres backend for 80 points x {5, 10,
// 20, 40} keyframes, dense and sparse Schur, with the accuracy reached on the same scene.
//
// Data: tests/engine/ba/ba_scene.h (converged test rig with distortion, yaw -60..60, pitch +-20,
// each point seen only where it faces the camera), poses 1-3 deg / 5 mm and points 1.5 mm off,
// 0.2 px noise. Times are CPU times (the build machine is shared).
//
// Writes a JSON summary only when asked: --out FILE, or the GAZEFLOW_BENCH_OUT environment
// variable; a plain, filtered or --benchmark_list_tests run writes nothing.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/ba/bundle_adjuster.h"
#include "host/io/atomic_file.h"
#include "tests/engine/ba/ba_scene.h"

namespace gazeflow {
namespace {

constexpr int kPoints = 80;
constexpr int kKeyframeCounts[] = {5, 10, 20, 40};

struct Row {
  int keyframes = 0;
  std::string solver;
  int observations = 0;
  int points_optimised = 0;
  int iterations = 0;
  double initial_rms_px = 0, final_rms_px = 0;
  double max_rotation_err_deg = 0, max_translation_err_mm = 0, rms_point_err_mm = 0;
  double cpu_ms = 0, wall_ms = 0;
};
// Keyed by (solver, keyframes).
std::map<std::pair<int, int>, Row>& rows() {
  static std::map<std::pair<int, int>, Row> r;
  return r;
}

void BM_BundleAdjust(benchmark::State& state) {
  const int keyframes = static_cast<int>(state.range(0));
  const BaLinearSolver solver = static_cast<BaLinearSolver>(state.range(1));
  testing::BaSceneOptions so;
  so.num_points = kPoints;
  so.num_keyframes = keyframes;
  const testing::BaScene scene = testing::make_ba_scene(so);
  BaOptions options;
  options.linear_solver = solver;
  std::unique_ptr<BundleAdjuster> ba;
  if (Status s = make_ceres_bundle_adjuster(options, &ba); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  BaResult result;
  for (auto _ : state) {
    const Status s = ba->solve(scene.problem, &result);
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
  }
  // Point errors over the optimised points: with few keyframes the outermost column is seen once
  // and left out (min_observations_per_point), keeping its initial 1.5 mm perturbation.
  const testing::BaErrors e = testing::ba_errors(scene, result.points, result.keyframes,
                                                 options.min_observations_per_point);
  int optimised = 0;
  for (char c : result.point_optimised) optimised += c;
  state.counters["observations"] = static_cast<double>(scene.problem.observations.size());
  state.counters["iterations"] = result.iterations;
  state.counters["final_rms_px"] = result.final_rms_px;
  state.counters["rot_err_deg"] = e.max_rotation_deg;
  state.counters["point_rms_mm"] = e.rms_point_mm;
  state.counters["points_optimised"] = optimised;
  Row& row = rows()[{static_cast<int>(solver), keyframes}];
  row.points_optimised = optimised;
  row.keyframes = keyframes;
  row.solver = solver == BaLinearSolver::kDenseSchur ? "dense_schur" : "sparse_schur";
  row.observations = static_cast<int>(scene.problem.observations.size());
  row.iterations = result.iterations;
  row.initial_rms_px = result.initial_rms_px;
  row.final_rms_px = result.final_rms_px;
  row.max_rotation_err_deg = e.max_rotation_deg;
  row.max_translation_err_mm = e.max_translation_mm;
  row.rms_point_err_mm = e.rms_point_mm;
}

void keyframe_args(benchmark::internal::Benchmark* b) {
  for (BaLinearSolver s : {BaLinearSolver::kDenseSchur, BaLinearSolver::kSparseSchur})
    for (int k : kKeyframeCounts) b->Args({k, static_cast<int>(s)});
}
BENCHMARK(BM_BundleAdjust)
    ->Apply(keyframe_args)
    ->ArgNames({"keyframes", "solver"})
    ->Unit(benchmark::kMillisecond);

// Console output as usual, plus the time per solve of every run for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.iterations == 0 || r.error_occurred) continue;
      // run_name.args is "keyframes:K/solver:S".
      int k = 0, s = 0;
      if (std::sscanf(r.run_name.args.c_str(), "keyframes:%d/solver:%d", &k, &s) != 2) continue;
      const auto it = rows().find({s, k});
      if (it == rows().end()) continue;
      const double n = static_cast<double>(r.iterations);
      it->second.cpu_ms = r.cpu_accumulated_time / n * 1e3;
      it->second.wall_ms = r.real_accumulated_time / n * 1e3;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

std::string summary_json() {
  std::ostringstream j;
  j << "{\n  \"benchmark\": \"ba\",\n  \"points\": " << kPoints
    << ",\n  \"noise_px\": 0.2,\n  \"perturbation\": \"poses 1-3 deg / 5 mm, points 1.5 mm\",\n"
    << "  \"results\": [\n";
  bool first = true;
  for (const auto& [key, r] : rows()) {
    if (!first) j << ",\n";
    first = false;
    j << "    {\"solver\": \"" << r.solver << "\", \"keyframes\": " << r.keyframes
      << ", \"observations\": " << r.observations
      << ", \"points_optimised\": " << r.points_optimised << ", \"cpu_ms\": " << r.cpu_ms
      << ", \"wall_ms\": " << r.wall_ms << ", \"iterations\": " << r.iterations
      << ", \"initial_rms_px\": " << r.initial_rms_px << ", \"final_rms_px\": " << r.final_rms_px
      << ", \"max_rotation_err_deg\": " << r.max_rotation_err_deg
      << ", \"max_translation_err_mm\": " << r.max_translation_err_mm
      << ", \"rms_point_err_mm\": " << r.rms_point_err_mm << "}";
  }
  j << "\n  ]\n}\n";
  return j.str();
}

// Takes --out FILE / --out=FILE out of argv (Google Benchmark rejects flags it does not know).
std::string take_out_flag(int* argc, char** argv) {
  std::string out;
  int w = 1;
  for (int i = 1; i < *argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < *argc) {
      out = argv[++i];
    } else if (std::strncmp(argv[i], "--out=", 6) == 0) {
      out = argv[i] + 6;
    } else {
      argv[w++] = argv[i];
    }
  }
  *argc = w;
  return out;
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) {
  std::string out = gazeflow::take_out_flag(&argc, argv);
  if (out.empty()) {
    if (const char* env = std::getenv("GAZEFLOW_BENCH_OUT")) out = env;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  gazeflow::SummaryReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();

  if (!gazeflow::rows().empty()) {
    std::printf("\n%-14s %9s %6s %6s %9s %9s %6s %10s %11s %10s %11s\n", "solver", "keyframes",
                "obs", "points", "cpu_ms", "wall_ms", "iters", "final_px", "rot_err_deg",
                "t_err_mm", "pt_rms_mm");
    for (const auto& [key, r] : gazeflow::rows())
      std::printf("%-14s %9d %6d %6d %9.2f %9.2f %6d %10.4f %11.4f %10.4f %11.4f\n",
                  r.solver.c_str(), r.keyframes, r.observations, r.points_optimised, r.cpu_ms,
                  r.wall_ms, r.iterations, r.final_rms_px, r.max_rotation_err_deg,
                  r.max_translation_err_mm, r.rms_point_err_mm);
  }
  if (out.empty()) return 0;  // nothing asked for, nothing written
  // A filtered or list-only run must not write a partial summary.
  constexpr size_t kAll = 2 * std::size(gazeflow::kKeyframeCounts);
  if (gazeflow::rows().size() != kAll) {
    std::printf("partial run: %s not written\n", out.c_str());
    return 0;
  }
  const gazeflow::Status st = gazeflow::write_file_atomic(out, gazeflow::summary_json());
  if (!st.ok()) {
    std::fprintf(stderr, "bench_ba: %s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
