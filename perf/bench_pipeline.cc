// End-to-end pipeline throughput on a simulated 1392x1040 `driving` session (rendered into a
// temp dir at start): decoding alone (SessionReader), one session through the session graph
// with the CPU and the Vulkan kernels (decoding included), 4 sessions in one graph vs 1
// (aggregate throughput), one session without bundle adjustment (what BA costs on the frame
// path), tracking alone on frames decoded beforehand, peak RSS per session, and decoding the
// same frames from FFV1, MJPEG and H.264 videos (OpenCV's FFmpeg backend) against the PNG
// folders. Prints the summary JSON; writes it only where told.
//
// Environment: GAZEFLOW_BENCH_FRAMES (default 60), GAZEFLOW_BENCH_SESSION (an existing
// session dir instead of rendering), GAZEFLOW_BENCH_JSON (write the summary there, e.g.
// perf/results/pipeline.json), GAZEFLOW_BENCH_SOFTWARE_VULKAN=1 (measure Vulkan on lavapipe).
#include <benchmark/benchmark.h>

#include <malloc.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <tuple>

#include <opencv2/videoio.hpp>

#include "graph/session_graph.h"
#include "graph/tracker_processor.h"
#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/io/session_reader.h"
#include "host/run/session_runner.h"
#include "host/sim/simulator.h"
#include "kernels/kernel_set.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Measure {
  bool ok = false;
  std::string device;
  int sessions = 0;
  int frames = 0;  // over all sessions
  double wall_s = 0;
  double fps = 0;  // frames / wall_s (aggregate)
  double rss_mb_per_session = 0;
  BatchStats batch;
  int ba_runs = 0;         // over all sessions
  double ba_solve_ms = 0;  // total solver time of those runs
  int extensions = 0;
  double bytes_per_frame = 0;  // decode benchmarks: input bytes per stereo frame
  double psnr_db = 0;          // video decode benchmarks: against the PNG frames (inf: lossless)
};
std::map<std::string, Measure> g_results;
fs::path g_tmp;
std::string g_session;
int g_frames = 0;

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

// VmRSS / VmHWM of this process in MiB.
double proc_status_mb(const std::string& key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) return std::atof(line.c_str() + key.size() + 1) / 1024.0;
  return 0;
}
// Returns freed heap to the system (else a measurement reuses pages an earlier one freed and
// its peak looks smaller), then resets VmHWM to the current RSS (Linux >= 4.0).
void reset_peak_rss() {
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
}

const std::string& session_dir() {
  if (g_session.empty()) {
    if (const char* s = std::getenv("GAZEFLOW_BENCH_SESSION"); s && *s) {
      g_session = s;
    } else {
      SimOptions o;
      o.scenario = "driving";
      o.seconds = (env_int("GAZEFLOW_BENCH_FRAMES", 60) + 0.5) / o.fps;
      g_session = (g_tmp / "driving").string();
      std::fprintf(stderr, "rendering %s (%.1f s of driving at 1392x1040)...\n", g_session.c_str(),
                   o.seconds);
      if (Status s = render_session(o, g_session); !s.ok()) {
        std::fprintf(stderr, "bench_pipeline: %s\n", s.message().c_str());
        std::exit(1);
      }
    }
    SessionReader r;
    if (Status s = r.open(g_session); !s.ok()) {
      std::fprintf(stderr, "bench_pipeline: %s\n", s.message().c_str());
      std::exit(1);
    }
    g_frames = r.frame_count();
  }
  return g_session;
}

// Input bytes of a session directory's frames (both cameras), per stereo frame.
double frame_bytes(const fs::path& dir, int frames) {
  uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "rig.yml" && e.path().extension() != ".csv")
      total += e.file_size();
  return frames > 0 ? static_cast<double>(total) / frames : 0;
}

// Reads every frame of `dir` with SessionReader, timed, into `m` (fps, input bytes per frame);
// false after SkipWithError.
bool measure_decode(benchmark::State& state, const std::string& dir, Measure* m) {
  for (auto _ : state) {
    SessionReader r;
    if (Status s = r.open(dir); !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return false;
    }
    const auto t0 = Clock::now();
    StereoFrame f;
    Status s;
    int n = 0;
    while (r.next(&f, &s)) ++n;
    m->wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    m->frames = n;
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return false;
    }
  }
  m->ok = m->frames > 0;
  m->sessions = 1;
  m->fps = m->frames / m->wall_s;
  m->bytes_per_frame = frame_bytes(dir, m->frames);
  state.counters["stereo_fps"] = m->fps;
  state.counters["kb_per_frame"] = m->bytes_per_frame / 1024;
  return m->ok;
}

// The PNG session's frames as two grey videos (right.<ext>, left.<ext>) beside its rig.yml;
// empty with `error` set when OpenCV's FFmpeg cannot write that codec.
std::string video_session(const std::string& codec, const char* fourcc, const char* ext,
                          std::string* error) {
  const std::string& png = session_dir();
  const fs::path dir = g_tmp / ("video_" + codec);
  if (fs::exists(dir / "rig.yml")) return dir.string();
  fs::create_directories(dir);
  SessionReader r;
  if (Status s = r.open(png); !s.ok()) {
    *error = s.message();
    return "";
  }
  const cv::Size size(r.rig().image_width, r.rig().image_height);
  const int cc = cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]);
  cv::VideoWriter right((dir / ("right" + std::string(ext))).string(), cv::CAP_FFMPEG, cc,
                        r.rig().fps, size, false);
  cv::VideoWriter left((dir / ("left" + std::string(ext))).string(), cv::CAP_FFMPEG, cc,
                       r.rig().fps, size, false);
  if (!right.isOpened() || !left.isOpened()) {
    *error = "OpenCV's FFmpeg backend cannot write " + codec + " (" + fourcc + ")";
    return "";
  }
  StereoFrame f;
  Status s;
  while (r.next(&f, &s)) {
    right.write(f.right);
    left.write(f.left);
  }
  right.release();
  left.release();
  fs::copy_file(fs::path(png) / "rig.yml", dir / "rig.yml");
  return dir.string();
}

void bench_decode_video(benchmark::State& state, const std::string& codec, const char* fourcc,
                        const char* ext) {
  std::string error;
  const std::string dir = video_session(codec, fourcc, ext, &error);
  if (dir.empty()) {
    state.SkipWithError(error.c_str());
    return;
  }
  Measure m;
  if (!measure_decode(state, dir, &m)) return;
  // What the codec did to the pixels (not timed): PSNR over both cameras of every frame.
  SessionReader png, video;
  if (png.open(session_dir()).ok() && video.open(dir).ok()) {
    StereoFrame a, b;
    Status sa, sb;
    double se = 0, px = 0;
    while (png.next(&a, &sa) && video.next(&b, &sb)) {
      se += std::pow(cv::norm(a.right, b.right, cv::NORM_L2), 2) +
            std::pow(cv::norm(a.left, b.left, cv::NORM_L2), 2);
      px += 2.0 * a.right.total();
    }
    m.psnr_db = se > 0 ? 10 * std::log10(255.0 * 255.0 / (se / px)) : INFINITY;
    state.counters["psnr_db"] = m.psnr_db;
  }
  g_results["decode_" + codec] = m;
}

void bench_decode(benchmark::State& state) {
  const std::string& dir = session_dir();
  Measure m;
  if (measure_decode(state, dir, &m)) g_results["decode"] = m;
}

// Frames decoded beforehand: what the graph and the tracker cost without decoding.
class MemorySource final : public FrameSource {
 public:
  explicit MemorySource(const std::vector<StereoFrame>& frames) : frames_(frames) {}
  bool next(StereoFrame* frame, Status* status) override {
    *status = Status::Ok();
    if (next_ >= frames_.size()) return false;
    *frame = frames_[next_++];
    return true;
  }
  int frame_count() const override { return static_cast<int>(frames_.size()); }

 private:
  const std::vector<StereoFrame>& frames_;
  size_t next_ = 0;
};

// gaze: the chapter-6 stage too (eye jobs in the NCC batch, pupil projections per frame).
void bench_tracking_only(benchmark::State& state, bool gaze) {
  const std::string& dir = session_dir();
  SessionReader reader;
  if (Status s = reader.open(dir); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  std::vector<StereoFrame> frames;
  StereoFrame f;
  Status st;
  while (reader.next(&f, &st)) frames.push_back(f);
  KernelSet kernels;
  if (Status s = make_kernel_set(KernelSetOptions::of(Backend::kCpu), &kernels); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  Measure m;
  m.device = kernels.device;
  m.sessions = 1;
  for (auto _ : state) {
    std::unique_ptr<TrackerProcessor> tracker;
    RunOptions ro;
    ro.gaze = gaze;
    if (Status s = TrackerProcessor::Create(reader.rig(), tracker_options(ro),
                                            gaze ? kernels.projections.get() : nullptr, &tracker);
        !s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    MemorySource source(frames);
    SessionGraph graph(*kernels.ncc, {});
    SessionSpec spec;
    spec.source = &source;
    spec.processor = tracker.get();
    int n = 0;
    spec.on_result = [&n](const FrameResult&) {
      ++n;
      return Status::Ok();
    };
    graph.add_session(std::move(spec));
    const auto t0 = Clock::now();
    const Status s = graph.run();
    m.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const Status released = tracker->tracker().release(*kernels.ncc);
    if (!s.ok() || !released.ok()) {
      state.SkipWithError((s.ok() ? released : s).message().c_str());
      return;
    }
    m.frames = n;
    m.batch = graph.batch_stats();
  }
  m.ok = true;
  m.fps = m.frames / m.wall_s;
  state.counters["stereo_fps"] = m.fps;
  g_results[gaze ? "tracking_only" : "tracking_only_no_gaze"] = m;
}

void bench_pipeline(benchmark::State& state, Backend backend, int sessions, bool ba) {
  const std::string& dir = session_dir();
  KernelSet kernels;
  // Vulkan means a hardware GPU (what `auto` picks); a software rasteriser (lavapipe) only
  // with GAZEFLOW_BENCH_SOFTWARE_VULKAN=1: it is far slower than the CPU backend.
  const bool software_ok = env_int("GAZEFLOW_BENCH_SOFTWARE_VULKAN", 0) != 0;
  const Backend asked = backend == Backend::kVulkan && !software_ok ? Backend::kAuto : backend;
  if (Status s = make_kernel_set(KernelSetOptions::of(asked), &kernels); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  if (kernels.backend != backend) {
    state.SkipWithError(("no hardware Vulkan GPU: " + kernels.log).c_str());
    return;
  }
  const std::string name = std::string(backend_name(backend)) + "_" + std::to_string(sessions) +
                           (ba ? "" : "_no_ba");
  Measure m;
  m.device = kernels.device;
  m.sessions = sessions;
  for (auto _ : state) {
    std::vector<SessionJob> jobs;
    for (int i = 0; i < sessions; ++i)
      jobs.push_back({dir, (g_tmp / ("out_" + name + "_" + std::to_string(i))).string(), ""});
    RunOptions o;
    o.backend = backend;
    o.jobs = sessions;
    o.bundle_adjustment = ba;
    std::vector<SessionReport> reports;
    reset_peak_rss();
    const double base_mb = proc_status_mb("VmRSS");
    const auto t0 = Clock::now();
    const Status s = run_sessions(jobs, o, kernels, nullptr, &reports, &m.batch);
    m.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    m.rss_mb_per_session = (proc_status_mb("VmHWM") - base_mb) / sessions;
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    m.frames = m.ba_runs = m.extensions = 0;
    m.ba_solve_ms = 0;
    for (const auto& r : reports) {
      if (r.exit_code != kExitOk) {
        state.SkipWithError(r.message.c_str());
        return;
      }
      m.frames += r.summary.frames;
      m.ba_runs += r.summary.ba_runs;
      m.ba_solve_ms += r.summary.ba_solve_ms;
      m.extensions += r.summary.extensions;
    }
  }
  m.ok = true;
  m.fps = m.frames / m.wall_s;
  state.counters["stereo_fps_aggregate"] = m.fps;
  state.counters["stereo_fps_per_session"] = m.fps / sessions;
  state.counters["peak_rss_mb_per_session"] = m.rss_mb_per_session;
  state.counters["kernel_dispatches"] = static_cast<double>(m.batch.dispatches);
  state.counters["kernel_requests"] = static_cast<double>(m.batch.requests);
  state.counters["ba_runs"] = m.ba_runs;
  state.counters["ba_ms_per_run"] = m.ba_runs ? m.ba_solve_ms / m.ba_runs : 0;
  g_results[name] = m;
}

void write_measure(json::JsonWriter& w, const char* key, const std::string& name) {
  w.key(key);
  auto it = g_results.find(name);
  if (it == g_results.end() || !it->second.ok) {
    w.null();
    return;
  }
  const Measure& m = it->second;
  w.begin_object();
  if (!m.device.empty()) w.key("device").value(m.device);
  w.key("sessions").value(m.sessions);
  w.key("frames").value(m.frames);
  w.key("wall_s").value(m.wall_s);
  w.key("stereo_fps_aggregate").value(m.fps);
  w.key("stereo_fps_per_session").value(m.fps / m.sessions);
  if (m.bytes_per_frame > 0) w.key("input_kb_per_stereo_frame").value(m.bytes_per_frame / 1024);
  if (m.psnr_db > 0) {
    if (std::isinf(m.psnr_db)) w.key("psnr_db").value("lossless");
    else w.key("psnr_db").value(m.psnr_db);
  }
  if (name.rfind("decode", 0) != 0 && name != "tracking_only") {
    w.key("peak_rss_mb_per_session").value(m.rss_mb_per_session);
    w.key("kernel_requests").value(m.batch.requests);
    w.key("kernel_dispatches").value(m.batch.dispatches);
    w.key("max_requests_per_dispatch").value(m.batch.max_requests);
    w.key("extensions").value(m.extensions);
    w.key("ba_runs").value(m.ba_runs);
    w.key("ba_ms_per_run").value(m.ba_runs ? m.ba_solve_ms / m.ba_runs : std::nan(""));
  }
  w.end_object();
}

double ratio(const std::string& a, const std::string& b) {
  auto x = g_results.find(a), y = g_results.find(b);
  if (x == g_results.end() || y == g_results.end() || !x->second.ok || !y->second.ok) return std::nan("");
  return x->second.fps / y->second.fps;
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) {
  using namespace gazeflow;
  g_tmp = fs::temp_directory_path() / ("gazeflow_bench_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(g_tmp);
  benchmark::RegisterBenchmark("pipeline/decode_only", bench_decode)
      ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
  for (const auto& [codec, fourcc, ext] :
       {std::tuple<std::string, const char*, const char*>{"ffv1", "FFV1", ".mkv"},
        {"mjpeg", "MJPG", ".avi"},
        {"h264", "avc1", ".mp4"}})
    benchmark::RegisterBenchmark(("pipeline/decode_only/" + codec).c_str(), bench_decode_video,
                                 codec, fourcc, ext)
        ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
  benchmark::RegisterBenchmark("pipeline/cpu/tracking_only_predecoded", bench_tracking_only, true)
      ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
  benchmark::RegisterBenchmark("pipeline/cpu/tracking_only_predecoded/gaze:off",
                               bench_tracking_only, false)
      ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
  for (Backend b : {Backend::kCpu, Backend::kVulkan})
    for (int n : {1, 4})
      benchmark::RegisterBenchmark(
          ("pipeline/" + std::string(backend_name(b)) + "/sessions:" + std::to_string(n)).c_str(),
          bench_pipeline, b, n, true)
          ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
  benchmark::RegisterBenchmark("pipeline/cpu/sessions:1/ba:off", bench_pipeline, Backend::kCpu, 1,
                               false)
      ->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();

  json::JsonWriter w;
  w.begin_object();
  w.key("session").begin_object();
  const char* given = std::getenv("GAZEFLOW_BENCH_SESSION");
  if (given && *given)
    w.key("path").value(g_session);
  else
    w.key("scenario").value("driving").key("width").value(1392).key("height").value(1040);
  w.key("frames").value(g_frames).end_object();
  w.key("hardware_threads").value(static_cast<int>(std::thread::hardware_concurrency()));
  write_measure(w, "decode_only", "decode");
  write_measure(w, "decode_only_ffv1", "decode_ffv1");
  write_measure(w, "decode_only_mjpeg", "decode_mjpeg");
  write_measure(w, "decode_only_h264", "decode_h264");
  write_measure(w, "cpu_tracking_only_predecoded", "tracking_only");
  write_measure(w, "cpu_tracking_only_predecoded_no_gaze", "tracking_only_no_gaze");
  write_measure(w, "cpu_1_session", "cpu_1");
  write_measure(w, "cpu_4_sessions", "cpu_4");
  write_measure(w, "cpu_1_session_no_ba", "cpu_1_no_ba");
  w.key("everything_vs_no_ba_cpu_1_session").value(ratio("cpu_1", "cpu_1_no_ba"));
  write_measure(w, "vulkan_1_session", "vulkan_1");
  write_measure(w, "vulkan_4_sessions", "vulkan_4");
  w.key("batch4_vs_1_aggregate_ratio_cpu").value(ratio("cpu_4", "cpu_1"));
  w.key("batch4_vs_1_aggregate_ratio_vulkan").value(ratio("vulkan_4", "vulkan_1"));
  w.key("vulkan_vs_cpu_1_session").value(ratio("vulkan_1", "cpu_1"));
  w.end_object();
  std::printf("%s\n", w.str().c_str());
  const char* out = std::getenv("GAZEFLOW_BENCH_JSON");
  if (out && *out && !g_results.empty()) {
    if (Status s = write_file_atomic(out, w.str()); !s.ok())
      std::fprintf(stderr, "bench_pipeline: %s\n", s.message().c_str());
    else
      std::printf("wrote %s\n", out);
  }
  std::error_code ec;
  fs::remove_all(g_tmp, ec);
  return 0;
}
