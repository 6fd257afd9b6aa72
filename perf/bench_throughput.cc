// Throughput of many sessions through the real session graph (docs/graph.md "Many
// sessions"): N concurrent
// sessions of the same simulator frames, rendered once and held in memory, so that the
// kernel path and the tracking stages are measured rather than the disk or the PNG decoder.
// Each session has its own FaceTracker (`gazeflow run` defaults, gaze on) and all share one
// graph, as `gazeflow batch -j N` does; on the CPU each session either has kernels of its own
// (`own`, what batch does) or all share the batched kernel node (`shared`, as on Vulkan). Per backend and N: aggregate stereo
// frames/s, the share of the wall time inside NccKernel::run, dispatches per request, and
// frame latency (the frame leaving its source -> its result reaching the sink), p50 / p99.
// Prints progress on stderr and the JSON result on stdout; writes it to --out FILE only.
// A plain program, not a Google Benchmark: one timed run per configuration is the design.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "graph/locked_kernel.h"
#include "graph/session_graph.h"
#include "graph/tracker_processor.h"
#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/run/run_options.h"
#include "host/sim/simulator.h"
#include "kernels/kernel_set.h"

namespace gazeflow {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: bench_throughput [--sessions LIST] [--frames N] [--backends LIST] [--scenario S]\n"
    "                        [--in-flight N] [--cpu-modes LIST] [--out FILE]\n"
    "  --sessions LIST  concurrent sessions per run, comma-separated (default 1,4,16,64)\n"
    "  --frames N       simulator frames per session, rendered once (default 60)\n"
    "  --backends LIST  cpu, vulkan (default cpu,vulkan; vulkan is skipped, with the reason,\n"
    "                   when no Vulkan device opens; lavapipe counts as one)\n"
    "  --scenario S     simulator scenario (default driving)\n"
    "  --in-flight N    frames in flight per session (default 4, as gazeflow run)\n"
    "  --cpu-modes LIST on cpu: own (kernels per session, what gazeflow does), shared (one\n"
    "                   batched kernel node for all, as on vulkan); default own,shared\n"
    "  --out FILE       also write the JSON there (atomically)\n"
    "Every session tracks the same frames, so each session's results equal a solo run's.\n";

struct Args {
  std::vector<int> sessions{1, 4, 16, 64};
  int frames = 60;
  std::vector<std::string> backends{"cpu", "vulkan"};
  std::string scenario = "driving";
  int in_flight = 4;
  std::vector<std::string> cpu_modes{"own", "shared"};
  std::string out;
};

bool parse_list(const std::string& v, std::vector<std::string>* out) {
  out->clear();
  size_t a = 0;
  while (a <= v.size()) {
    const size_t b = std::min(v.find(',', a), v.size());
    if (b == a) return false;
    out->push_back(v.substr(a, b - a));
    a = b + 1;
  }
  return !out->empty();
}

bool parse_int(const std::string& v, int lo, int* out) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || x < lo || x > 1000000) return false;
  *out = static_cast<int>(x);
  return true;
}

// Returns 0 to run, else the exit code (usage errors name the flag).
int parse(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      return -1;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_throughput: %s needs a value\n%s", k.c_str(), kUsage);
      return 2;
    }
    const std::string v = argv[++i];
    bool ok = true;
    std::vector<std::string> items;
    if (k == "--sessions") {
      ok = parse_list(v, &items);
      a->sessions.clear();
      for (const std::string& s : items) {
        int n = 0;
        ok = ok && parse_int(s, 1, &n);
        a->sessions.push_back(n);
      }
    } else if (k == "--frames") {
      ok = parse_int(v, 1, &a->frames);
    } else if (k == "--backends") {
      ok = parse_list(v, &a->backends);
      for (const std::string& b : a->backends) ok = ok && (b == "cpu" || b == "vulkan");
    } else if (k == "--scenario") {
      a->scenario = v;
    } else if (k == "--in-flight") {
      ok = parse_int(v, 1, &a->in_flight);
    } else if (k == "--cpu-modes") {
      ok = parse_list(v, &a->cpu_modes);
      for (const std::string& m : a->cpu_modes) ok = ok && (m == "own" || m == "shared");
    } else if (k == "--out") {
      a->out = v;
    } else {
      std::fprintf(stderr, "bench_throughput: unknown option %s\n%s", k.c_str(), kUsage);
      return 2;
    }
    if (!ok) {
      std::fprintf(stderr, "bench_throughput: bad value for %s: %s\n", k.c_str(), v.c_str());
      return 2;
    }
  }
  return 0;
}

// The kernel with the wall time during which it had work: a run, or batches between
// their submit and the end of their collect (several may overlap: the union is counted).
// run/submit come from one caller at a time, collect from another thread.
class TimedKernel final : public NccKernel {
 public:
  explicit TimedKernel(NccKernel& inner) : inner_(inner) {}
  const char* name() const override { return inner_.name(); }
  Status add_texture(const NccTexture& t, int* id) override { return inner_.add_texture(t, id); }
  Status update_texture(int id, const cv::Mat& p) override { return inner_.update_texture(id, p); }
  Status remove_texture(int id) override { return inner_.remove_texture(id); }
  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& options = {},
             NccMaps* maps = nullptr) override {
    begin();
    Status s = inner_.run(images, jobs, results, options, maps);
    end();
    return s;
  }
  int max_in_flight() const override { return inner_.max_in_flight(); }
  Status submit(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                std::span<NccResult> results, const NccRunOptions& options, NccMaps* maps,
                NccTicket* ticket) override {
    begin();
    Status s = inner_.submit(images, jobs, results, options, maps, ticket);
    if (!s.ok()) end();
    return s;
  }
  Status collect(NccTicket* ticket) override {
    Status s = inner_.collect(ticket);
    end();
    return s;
  }
  double run_s() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return run_s_;
  }

 private:
  void begin() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_++ == 0) since_ = Clock::now();
  }
  void end() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (--busy_ == 0) run_s_ += std::chrono::duration<double>(Clock::now() - since_).count();
  }
  NccKernel& inner_;
  mutable std::mutex mutex_;
  int busy_ = 0;
  Clock::time_point since_;
  double run_s_ = 0;
};

// The held frames, stamped when each leaves the source (for the latency).
class HeldSource final : public FrameSource {
 public:
  explicit HeldSource(const std::vector<StereoFrame>& frames)
      : frames_(frames), left_at_(frames.size()) {}
  bool next(StereoFrame* frame, Status* status) override {
    *status = Status::Ok();
    if (next_ >= frames_.size()) return false;
    left_at_[next_] = Clock::now();
    *frame = frames_[next_++];  // shares the pixels: nothing downstream writes them
    return true;
  }
  int frame_count() const override { return static_cast<int>(frames_.size()); }
  Clock::time_point left_at(int position) const { return left_at_[position]; }

 private:
  const std::vector<StereoFrame>& frames_;
  std::vector<Clock::time_point> left_at_;
  size_t next_ = 0;
};

struct RunResult {
  bool ok = false;
  std::string error;
  int sessions = 0;
  int frames = 0;
  double wall_s = 0;
  double kernel_s = 0;
  BatchStats batch;
  std::vector<double> latency_ms;
  int poses = 0;  // frames with a pose, summed over sessions (each session the same)
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

RunResult run_sessions(const std::vector<StereoFrame>& frames, const StereoRig& rig,
                       KernelSet& kernels, int n, int in_flight, bool own) {
  RunResult r;
  r.sessions = n;
  TimedKernel timed(*kernels.ncc);
  LockedProjectionKernel projections(*kernels.projections);
  // own: each session's kernels, as gazeflow batch makes them on the CPU.
  std::vector<std::unique_ptr<NccKernel>> own_ncc;
  std::vector<std::unique_ptr<TimedKernel>> own_timed;
  std::vector<std::unique_ptr<ProjectionKernel>> own_projections;
  RunOptions ro;  // gazeflow run's defaults: gaze on, bundle adjustment on
  const TrackerOptions options = tracker_options(ro);
  std::vector<std::unique_ptr<HeldSource>> sources;
  std::vector<std::unique_ptr<TrackerProcessor>> trackers;
  std::vector<Status> ends(n, Status::Ok());
  std::mutex latency_mutex;
  std::atomic<int> poses{0}, rows{0};
  SessionGraphOptions go;
  go.in_flight = in_flight;
  {
    SessionGraph graph(timed, go);
    for (int i = 0; i < n; ++i) {
      sources.push_back(std::make_unique<HeldSource>(frames));
      ProjectionKernel* gaze_kernel = &projections;
      if (own) {
        own_ncc.push_back(kernels.make_session_ncc());
        own_timed.push_back(std::make_unique<TimedKernel>(*own_ncc.back()));
        own_projections.push_back(kernels.make_session_projections());
        gaze_kernel = own_projections.back().get();
      }
      std::unique_ptr<TrackerProcessor> t;
      if (Status s = TrackerProcessor::Create(rig, options, gaze_kernel, &t); !s.ok()) {
        r.error = s.message();
        return r;
      }
      trackers.push_back(std::move(t));
      HeldSource* src = sources.back().get();
      SessionSpec spec;
      spec.source = src;
      spec.processor = trackers.back().get();
      if (own) spec.kernel = own_timed.back().get();
      auto position = std::make_shared<int>(0);
      spec.on_result = [&, src, position](const FrameResult& fr) {
        const double ms =
            std::chrono::duration<double, std::milli>(Clock::now() - src->left_at((*position)++)).count();
        {
          std::lock_guard<std::mutex> l(latency_mutex);
          r.latency_ms.push_back(ms);
        }
        if (fr.success) ++poses;
        ++rows;
        return Status::Ok();
      };
      spec.on_end = [&ends, i](const Status& s) { ends[i] = s; };
      graph.add_session(std::move(spec));
    }
    const auto t0 = Clock::now();
    const Status s = graph.run();
    r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    r.batch = graph.batch_stats();
    if (!s.ok()) {
      r.error = s.message();
      return r;
    }
  }
  for (int i = 0; i < n; ++i) {
    if (!ends[i].ok()) {
      r.error = "session " + std::to_string(i) + ": " + ends[i].message();
      return r;
    }
    if (Status s = trackers[i]->tracker().release(own ? *own_ncc[i] : *kernels.ncc); !s.ok()) {
      r.error = s.message();
      return r;
    }
  }
  r.frames = rows;
  r.poses = poses;
  r.kernel_s = timed.run_s();
  for (const auto& t : own_timed) r.kernel_s += t->run_s();  // concurrent: may exceed wall_s
  r.ok = true;
  return r;
}

void write_run(const RunResult& r, json::JsonWriter* w) {
  w->begin_object().key("sessions").value(r.sessions);
  if (!r.ok) {
    w->key("error").value(r.error).end_object();
    return;
  }
  w->key("frames").value(r.frames);
  w->key("frames_with_pose").value(r.poses);
  w->key("wall_s").value(r.wall_s);
  w->key("stereo_fps_aggregate").value(r.frames / r.wall_s);
  w->key("stereo_fps_per_session").value(r.frames / r.wall_s / r.sessions);
  w->key("kernel_s").value(r.kernel_s);
  w->key("kernel_time_share").value(r.kernel_s / r.wall_s);
  w->key("requests").value(r.batch.requests);
  w->key("dispatches").value(r.batch.dispatches);
  w->key("dispatches_per_request")
      .value(r.batch.requests ? static_cast<double>(r.batch.dispatches) / r.batch.requests : 0.0);
  w->key("largest_batch_requests").value(r.batch.max_requests);
  w->key("jobs_per_dispatch")
      .value(r.batch.dispatches ? static_cast<double>(r.batch.jobs) / r.batch.dispatches : 0.0);
  w->key("latency_ms_p50").value(percentile(r.latency_ms, 0.50));
  w->key("latency_ms_p99").value(percentile(r.latency_ms, 0.99));
  w->end_object();
}

// One backend (and on the CPU, one kernel mode) over every --sessions count: one JSON object.
void bench_backend(const Args& a, const std::string& name, const std::string& mode,
                   const std::vector<StereoFrame>& frames, const StereoRig& rig,
                   json::JsonWriter* w) {
  const bool own = mode == "own";
  w->begin_object().key("backend").value(name).key("kernels").value(mode);
  KernelSetOptions ko;
  ko.backend = name == "vulkan" ? Backend::kVulkan : Backend::kCpu;
  KernelSet kernels;
  if (Status s = make_kernel_set(ko, &kernels); !s.ok()) {
    std::fprintf(stderr, "bench_throughput: %s skipped: %s\n", name.c_str(), s.message().c_str());
    w->key("skipped").value(s.message()).end_object();
    return;
  }
  w->key("device").value(kernels.device);
  w->key("runs").begin_array();
  for (int n : a.sessions) {
    std::fprintf(stderr, "bench_throughput: %s (%s kernels), %d session(s) x %zu frames ...\n",
                 name.c_str(), mode.c_str(), n, frames.size());
    const RunResult r = run_sessions(frames, rig, kernels, n, a.in_flight, own);
    if (r.ok)
      std::fprintf(stderr, "  %.1f stereo frames/s aggregate, kernel %.0f %% of the wall time, "
                   "%.2f dispatches per request, latency p50 %.0f ms p99 %.0f ms\n",
                   r.frames / r.wall_s, 100 * r.kernel_s / r.wall_s,
                   r.batch.requests ? double(r.batch.dispatches) / r.batch.requests : 0.0,
                   percentile(r.latency_ms, 0.5), percentile(r.latency_ms, 0.99));
    else
      std::fprintf(stderr, "  failed: %s\n", r.error.c_str());
    write_run(r, w);
  }
  w->end_array().end_object();
}

int main_impl(int argc, char** argv) {
  Args a;
  if (int rc = parse(argc, argv, &a); rc != 0) return rc < 0 ? 0 : rc;

  SimOptions so;
  so.scenario = a.scenario;
  std::unique_ptr<Simulator> sim;
  if (Status s = Simulator::Create(so, &sim); !s.ok()) {
    std::fprintf(stderr, "bench_throughput: simulator: %s\n", s.message().c_str());
    return 1;
  }
  const int n_frames = std::min(a.frames, sim->frame_count());
  std::fprintf(stderr, "bench_throughput: rendering %d frames of %s\n", n_frames, a.scenario.c_str());
  std::vector<StereoFrame> frames(n_frames);
  for (int f = 0; f < n_frames; ++f) {
    TruthRow truth;
    sim->render(f, &frames[f].left, &frames[f].right, &truth);
    frames[f].index = f;
    frames[f].time_s = sim->time_of(f);
  }

  json::JsonWriter w;
  w.begin_object();
  w.key("what").value("N concurrent sessions of the same in-memory frames through one session graph");
  w.key("scenario").value(a.scenario);
  w.key("frames_per_session").value(n_frames);
  w.key("image").value(std::to_string(so.width) + "x" + std::to_string(so.height));
  w.key("in_flight").value(a.in_flight);
  w.key("backends").begin_array();
  for (const std::string& name : a.backends) {
    const std::vector<std::string> modes =
        name == "cpu" ? a.cpu_modes : std::vector<std::string>{"shared"};
    for (const std::string& mode : modes) bench_backend(a, name, mode, frames, sim->rig(), &w);
  }
  w.end_array().end_object();
  const std::string text = w.str();
  std::fputs(text.c_str(), stdout);
  if (!a.out.empty()) {
    if (Status s = write_file_atomic(a.out, text); !s.ok()) {
      std::fprintf(stderr, "bench_throughput: %s\n", s.message().c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) { return gazeflow::main_impl(argc, argv); }
