// `gazeflow selfcheck`: the kernel self-check on the embedded workloads: the chosen backend
// against the OpenCV reference (three cv::matchTemplate calls per job), with timings.
#include <chrono>
#include <cstdio>

#include "host/cli/args.h"
#include "host/cli/command.h"
#include "host/selfcheck/ncc_workloads.h"
#include "kernels/kernel_set.h"

namespace gazeflow::cli {
namespace {

const char* kUsage =
    "usage: gazeflow selfcheck [--backend auto|vulkan|cpu] [--repeat N]\n"
    "\n"
    "Runs the multisize NCC kernel on the tracking workload (40 features x 2 cameras x\n"
    "2 textures, sizes 21/41/61, 33x33 windows) and the stereo workload (150 features,\n"
    "256-px epipolar band, sizes 25/61/91) on 1392x1040 frames, checks every result\n"
    "against three cv::matchTemplate calls per job, and prints the timings.\n";

struct Timing {
  double ms = 0;
  std::vector<NccResult> results;
};

Timing time_kernel(NccKernel& k, const selfcheck::Workload& w, int repeat, Status* status) {
  Timing t;
  const std::vector<NccJob> jobs = selfcheck::load_workload(k, w);
  t.results.resize(jobs.size());
  *status = k.run(w.images, jobs, t.results);  // warm-up (and Vulkan upload)
  if (!status->ok()) return t;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < repeat && status->ok(); ++i) *status = k.run(w.images, jobs, t.results);
  t.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / repeat;
  return t;
}

int run_selfcheck(int argc, char** argv) {
  Args args({"backend", "repeat"}, {});
  if (!args.parse(argc, argv)) {
    std::fprintf(stderr, "gazeflow selfcheck: %s\n%s", args.error().c_str(), kUsage);
    return 2;
  }
  if (args.help()) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  int repeat = 5;
  if (!args.get_int("repeat", &repeat) || repeat < 1) {
    std::fprintf(stderr, "gazeflow selfcheck: --repeat must be a positive integer\n");
    return 2;
  }
  auto backend = parse_backend(args.get_or("backend", "auto"));
  if (!backend) {
    std::fprintf(stderr, "gazeflow selfcheck: --backend must be auto, vulkan or cpu\n");
    return 2;
  }
  KernelSet kernels;
  if (Status s = make_kernel_set(KernelSetOptions::of(*backend), &kernels); !s.ok()) {
    std::fprintf(stderr, "gazeflow selfcheck: %s\n", s.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "gazeflow: %s\n", kernels.log.c_str());

  const std::string samples = selfcheck::samples_dir("/usr/share/doc/opencv-doc/examples/data");
  int failures = 0;
  for (const auto& w : {selfcheck::tracking_workload(samples), selfcheck::stereo_workload(samples)}) {
    Status s;
    auto reference = make_ncc_kernel_opencv();
    Timing ref = time_kernel(*reference, w, 1, &s);
    Timing got = time_kernel(*kernels.ncc, w, repeat, &s);
    if (!s.ok()) {
      std::fprintf(stderr, "gazeflow selfcheck: %s workload: %s\n", w.name.c_str(), s.message().c_str());
      return 1;
    }
    int peak_mismatch = 0;
    double max_diff = 0;
    for (size_t i = 0; i < ref.results.size(); ++i) {
      peak_mismatch += ref.results[i].peak != got.results[i].peak;
      max_diff = std::max(max_diff, double(std::abs(ref.results[i].score - got.results[i].score)));
    }
    failures += peak_mismatch > 0 || max_diff > 3e-3;
    std::printf("%-8s %4zu jobs  %s %7.2f ms  opencv reference %7.2f ms  speed-up %.2fx  "
                "peaks differing %d  max |score diff| %.1e  %s\n",
                w.name.c_str(), w.jobs.size(), kernels.ncc->name(), got.ms, ref.ms,
                ref.ms / got.ms, peak_mismatch, max_diff, peak_mismatch || max_diff > 3e-3 ? "FAIL" : "ok");
  }
  return failures ? 1 : 0;
}

}  // namespace

GAZEFLOW_COMMAND(selfcheck, "selfcheck", "check the NCC kernels against OpenCV and time them",
                 run_selfcheck);

}  // namespace gazeflow::cli
