// Google Benchmark of the multisize NCC kernel on the tracking and stereo workloads:
// CPU backend (1 thread and all threads), Vulkan backend, and the OpenCV reference (three
// cv::matchTemplate calls per job, 1 thread). Prints the ratios, and writes them as JSON to
// the path in GAZEFLOW_BENCH_JSON only (e.g. perf/results/kernels.json).
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>

#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <tbb/global_control.h>

#include "kernels/kernel_set.h"
#include "host/selfcheck/ncc_workloads.h"

namespace gazeflow {
namespace {

std::map<std::string, double> g_ms;         // benchmark name -> ms per batch
std::map<std::string, int> g_peak_mismatch; // vs reference
std::map<std::string, std::vector<cv::Point>> g_peaks;

const selfcheck::Workload& workload(const std::string& name) {
  static const std::string samples = selfcheck::samples_dir(GAZEFLOW_OPENCV_SAMPLES);
  static selfcheck::Workload tracking = selfcheck::tracking_workload(samples);
  static selfcheck::Workload stereo = selfcheck::stereo_workload(samples);
  return name == "tracking" ? tracking : stereo;
}

void run_bench(benchmark::State& state, const std::string& wl, const std::string& backend,
               int threads) {
  const selfcheck::Workload& w = workload(wl);
  std::unique_ptr<NccKernel> kernel;
  KernelSet set;
  if (backend == "opencv") {
    kernel = make_ncc_kernel_opencv();
  } else {
    KernelSetOptions o;
    o.backend = backend == "vulkan" ? Backend::kVulkan : Backend::kCpu;
    if (Status s = make_kernel_set(o, &set); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    state.SetLabel(set.device);
  }
  NccKernel& k = kernel ? *kernel : *set.ncc;
  const std::vector<NccJob> jobs = selfcheck::load_workload(k, w);
  std::vector<NccResult> results(jobs.size());
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  cv::setNumThreads(threads > 0 ? threads : -1);
  for (auto _ : state) {
    Status s = k.run(w.images, jobs, results);
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    benchmark::DoNotOptimize(results.data());
  }
  cv::setNumThreads(-1);
  std::vector<cv::Point> peaks;
  for (const auto& r : results) peaks.push_back(r.peak);
  g_peaks["ncc/" + wl + "/" + backend + (backend == "vulkan" ? "" : threads == 1 ? "_1thread" : "_all_threads")] = peaks;
  state.counters["jobs"] = static_cast<double>(jobs.size());
}

double to_ms(double t, benchmark::TimeUnit unit) {
  switch (unit) {
    case benchmark::kNanosecond: return t * 1e-6;
    case benchmark::kMicrosecond: return t * 1e-3;
    case benchmark::kMillisecond: return t;
    case benchmark::kSecond: return t * 1e3;
  }
  return t;
}

class Collector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (!r.error_occurred) g_ms[r.benchmark_name()] = to_ms(r.GetAdjustedRealTime(), r.time_unit);
    ConsoleReporter::ReportRuns(runs);
  }
};

double ms(const std::string& name) {
  auto it = g_ms.find(name);
  return it == g_ms.end() ? 0 : it->second;
}

int mismatches(const std::string& a, const std::string& b) {
  if (!g_peaks.count(a) || !g_peaks.count(b)) return -1;
  int n = 0;
  for (size_t i = 0; i < g_peaks[a].size(); ++i) n += g_peaks[a][i] != g_peaks[b][i];
  return n;
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) {
  using namespace gazeflow;
  for (const std::string wl : {"tracking", "stereo"}) {
    benchmark::RegisterBenchmark(("ncc/" + wl + "/opencv_1thread").c_str(), run_bench, wl, "opencv", 1)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("ncc/" + wl + "/cpu_1thread").c_str(), run_bench, wl, "cpu", 1)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("ncc/" + wl + "/cpu_all_threads").c_str(), run_bench, wl, "cpu", 0)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("ncc/" + wl + "/vulkan").c_str(), run_bench, wl, "vulkan", 0)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  Collector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  std::string json = "{\n";
  std::printf("\nratios (time of the first / time of the second; > 1 means the second is faster)\n");
  bool first = true;
  for (const std::string wl : {"tracking", "stereo"}) {
    const std::string p = "ncc/" + wl + "/";
    const double ref = ms(p + "opencv_1thread"), c1 = ms(p + "cpu_1thread"),
                 cn = ms(p + "cpu_all_threads"), vk = ms(p + "vulkan");
    auto ratio = [](double a, double b) { return a > 0 && b > 0 ? a / b : 0.0; };
    std::printf("%-9s opencv/cpu(1 thread) %.2fx   opencv/cpu(all) %.2fx   cpu(all)/vulkan %.2fx   "
                "peak mismatches cpu-vs-opencv %d, vulkan-vs-cpu %d\n",
                wl.c_str(), ratio(ref, c1), ratio(ref, cn), ratio(cn, vk),
                mismatches(p + "cpu_1thread", p + "opencv_1thread"),
                mismatches(p + "vulkan", p + "cpu_1thread"));
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%s  \"%s\": {\"opencv_1thread_ms\": %.3f, \"cpu_1thread_ms\": %.3f, "
                  "\"cpu_all_threads_ms\": %.3f, \"vulkan_ms\": %.3f, \"speedup_cpu_1thread_vs_opencv\": %.3f, "
                  "\"speedup_cpu_all_vs_opencv\": %.3f, \"speedup_vulkan_vs_cpu_all\": %.3f, "
                  "\"peak_mismatches_cpu_vs_opencv\": %d, \"peak_mismatches_vulkan_vs_cpu\": %d}",
                  first ? "" : ",\n", wl.c_str(), ref, c1, cn, vk, ratio(ref, c1), ratio(ref, cn),
                  ratio(cn, vk), mismatches(p + "cpu_1thread", p + "opencv_1thread"),
                  mismatches(p + "vulkan", p + "cpu_1thread"));
    json += buf;
    first = false;
  }
  json += "\n}\n";
  // Results are written only where told (perf/results/kernels.json is kept that way).
  const char* out = std::getenv("GAZEFLOW_BENCH_JSON");
  if (!out || !*out || g_ms.empty()) return 0;  // nothing asked, or a list-only run
  std::ofstream(out) << json;
  std::printf("wrote %s\n", out);
  return 0;
}
