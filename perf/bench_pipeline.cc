// End-to-end pipeline throughput on a simulated 1392x1040 `driving` session (rendered into a
// temp dir at start): decoding alone (SessionReader), one session through the session graph
// with the CPU and the Vulkan kernels (decoding included), 4 sessions in one graph vs 1
// (aggregate throughput), one session without bundle adjustment (what BA costs on the frame
// path), tracking alone on frames decoded beforehand, peak RSS per session, and decoding the
// same frames from FFV1, MJPEG and H.264 videos (OpenCV's FFmpeg backend) against the PNG
// folders. And one session run as `gazeflow run` runs it on the CPU path with every frame's
// StageTimes kept: the per-stage cost table of docs/pipeline.md ("Cost per stage"), printed
// after the runs and written into the JSON as "cpu_1_session_stage_costs".
// Prints the summary JSON; writes it only where told.
//
// Environment: GAZEFLOW_BENCH_FRAMES (default 60), GAZEFLOW_BENCH_SESSION (an existing
// session dir instead of rendering), GAZEFLOW_BENCH_JSON (write the summary there, e.g.
// perf/results/pipeline.json), GAZEFLOW_BENCH_SOFTWARE_VULKAN=1 (measure Vulkan on lavapipe),
// GAZEFLOW_BENCH_STAGE_CSV (every frame's stage times and counts of the stage-cost run there).
#include <benchmark/benchmark.h>

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <array>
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
#include <vector>

#include <opencv2/videoio.hpp>

#include "graph/session_graph.h"
#include "graph/tracker_processor.h"
#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/io/session_reader.h"
#include "host/io/zones_yaml.h"
#include "host/run/reader_source.h"
#include "host/run/session_analytics.h"
#include "host/run/session_output.h"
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

// --- the per-stage cost table -------------------------------------------------------------

// Every frame's record of one end-to-end CPU run, and the run's wall time.
struct StageRun {
  bool ok = false;
  double wall_s = 0;
  std::vector<StageTimes> frames;
};
StageRun g_stage_run;

// One session through the session graph as run_sessions (host/run/session_runner.cc) sets it
// up for the CPU backend: ReaderSource (PNG decoding split across frames in flight), the
// session's own CPU kernels, the gaze stage against the session's zones, poses.csv and
// events.csv row by row. Analytics and the row are timed apart (SessionOutput runs both in
// one call). No fingerprint, no summary.json: neither is per frame.
void bench_stage_costs(benchmark::State& state) {
  const std::string& dir = session_dir();
  KernelSet kernels;
  if (Status s = make_kernel_set(KernelSetOptions::of(Backend::kCpu), &kernels); !s.ok()) {
    state.SkipWithError(s.message().c_str());
    return;
  }
  StageRun run;
  for (auto _ : state) {
    SessionReader reader;
    RunOptions ro;
    ro.backend = Backend::kCpu;
    TrackerOptions to = tracker_options(ro);
    const fs::path zones = fs::path(dir) / "zones.yml";
    Status s = reader.open(dir);
    if (s.ok()) {
      if (fs::exists(zones)) s = load_zones(zones.string(), &to.gaze.zones);
      else to.gaze.zones = default_cabin_zones();
    }
    std::unique_ptr<NccKernel> ncc = kernels.make_session_ncc();
    std::unique_ptr<ProjectionKernel> projections = kernels.make_session_projections();
    std::unique_ptr<TrackerProcessor> tracker;
    if (s.ok()) s = TrackerProcessor::Create(reader.rig(), to, projections.get(), &tracker);
    const fs::path out = g_tmp / "out_stage_costs";
    SessionOutput output;
    SessionAnalytics analytics;
    if (s.ok()) s = output.open(out.string(), std::nullopt, reader.rig().fps);
    if (s.ok()) s = analytics.open((out / "events_timed.csv").string(), AnalyticsOptions{}, {});
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
    ReaderSource source(reader, -1);
    SessionGraph graph(*kernels.ncc, graph_options(ro, 1));
    SessionSpec spec;
    spec.source = &source;
    spec.processor = tracker.get();
    spec.kernel = ncc.get();
    run.frames.clear();
    spec.on_result = [&](const FrameResult& r) {
      StageTimes t = r.times;
      const auto t0 = Clock::now();
      Status st = output.write(r);
      const auto t1 = Clock::now();
      if (st.ok()) st = analytics.add(r);
      const auto t2 = Clock::now();
      t[PipelineStage::kOutput] = std::chrono::duration<double, std::micro>(t1 - t0).count();
      t[PipelineStage::kAnalytics] = std::chrono::duration<double, std::micro>(t2 - t1).count();
      run.frames.push_back(t);
      return st;
    };
    Status ended;
    spec.on_end = [&ended](const Status& e) { ended = e; };
    graph.add_session(std::move(spec));
    const auto t0 = Clock::now();
    s = graph.run();
    run.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (s.ok()) s = ended;
    if (s.ok()) s = tracker->tracker().release(*ncc);
    if (s.ok()) s = analytics.finish();
    if (s.ok()) s = output.finish();
    if (!s.ok()) {
      state.SkipWithError(s.message().c_str());
      return;
    }
  }
  run.ok = !run.frames.empty();
  state.counters["stereo_fps"] = run.frames.size() / run.wall_s;
  g_stage_run = std::move(run);
}

// Mean, 95th percentile (nearest rank) and maximum of `v`, in the units given.
struct Spread {
  double mean = 0, p95 = 0, max = 0;
};
Spread spread(std::vector<double> v) {
  Spread r;
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= v.size();
  std::sort(v.begin(), v.end());
  constexpr double kQuantile = 0.95;
  r.p95 = v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(kQuantile * v.size())) - 1)];
  r.max = v.back();
  return r;
}

// What kind of frame a record is: a model-creation attempt, a wide re-acquisition search,
// ordinary tracking, or neither (no model and no face).
const char* frame_kind(const StageTimes& t) {
  if (t[PipelineStage::kInitialise] > 0) return "initialise";
  if (t.total_ncc_jobs() == 0) return "no_search";
  return t.reacquire ? "reacquire" : "tracking";
}

// One row per frame: the stage times in ms, then the counts (for finding a slow frame's cause).
void write_stage_csv(const std::string& path) {
  std::string csv = "frame,kind";
  for (int k = 0; k < kPipelineStages; ++k)
    csv += std::string(",") + pipeline_stage_name(static_cast<PipelineStage>(k)) + "_ms";
  csv += ",ncc_jobs,ncc_candidates_face,ransac_iterations_right,ransac_iterations_left\n";
  char buf[64];
  for (size_t i = 0; i < g_stage_run.frames.size(); ++i) {
    const StageTimes& t = g_stage_run.frames[i];
    csv += std::to_string(i) + "," + frame_kind(t);
    for (double us : t.us) {
      std::snprintf(buf, sizeof buf, ",%.3f", us / 1000.0);
      csv += buf;
    }
    csv += "," + std::to_string(t.total_ncc_jobs()) + "," +
           std::to_string(t.ncc_candidates[0][0] + t.ncc_candidates[0][1]) + "," +
           std::to_string(t.ransac_iterations[0]) + "," + std::to_string(t.ransac_iterations[1]) +
           "\n";
  }
  if (Status s = write_file_atomic(path, csv); !s.ok())
    std::fprintf(stderr, "bench_pipeline: %s\n", s.message().c_str());
}

// Prints the table and writes it as "cpu_1_session_stage_costs".
void write_stage_costs(json::JsonWriter& w) {
  w.key("cpu_1_session_stage_costs");
  const StageRun& run = g_stage_run;
  if (!run.ok) {
    w.null();
    return;
  }
  const double n = static_cast<double>(run.frames.size());
  // Decoding runs ahead of tracking on the other core (frames in flight, docs/graph.md): it
  // is not on the frame path, whose stages run one after the other for each frame. Shares
  // are of the frame path.
  constexpr int kDecode = static_cast<int>(PipelineStage::kDecode);
  std::array<Spread, kPipelineStages> st;
  double path_mean = 0;
  for (int k = 0; k < kPipelineStages; ++k) {
    std::vector<double> v;
    for (const StageTimes& t : run.frames) v.push_back(t.us[k] / 1000.0);
    st[k] = spread(std::move(v));
    if (k != kDecode) path_mean += st[k].mean;
  }
  std::vector<double> totals;
  for (const StageTimes& t : run.frames) totals.push_back((t.total_us() - t.us[kDecode]) / 1000.0);
  const Spread total = spread(totals);
  const double total_mean = path_mean;

  std::printf("\nCost per stage (one session, CPU, %d frames, %.2f stereo fps end to end, "
              "%.1f ms wall per frame):\n",
              static_cast<int>(n), n / run.wall_s, 1000 * run.wall_s / n);
  std::printf("| stage | mean ms/frame | share of the frame path | p95 ms | max ms |\n"
              "|---|---|---|---|---|\n");
  for (int k = 0; k < kPipelineStages; ++k) {
    char share[32] = "(ahead, other core)";
    if (k != kDecode) std::snprintf(share, sizeof share, "%.1f %%", 100 * st[k].mean / total_mean);
    std::printf("| %s | %.2f | %s | %.2f | %.1f |\n",
                pipeline_stage_name(static_cast<PipelineStage>(k)), st[k].mean, share, st[k].p95,
                st[k].max);
  }
  std::printf("| **frame path** | %.2f | 100 %% | %.2f | %.1f |\n", total.mean, total.p95,
              total.max);

  // Counts per frame, over the frames that searched (NCC jobs in the request).
  struct Count {
    const char* name;
    std::vector<double> v;
  };
  std::vector<Count> counts = {{"ncc_jobs_face_right", {}},     {"ncc_jobs_face_left", {}},
                               {"ncc_jobs_eye_right", {}},      {"ncc_jobs_eye_left", {}},
                               {"ncc_candidates_face_right", {}}, {"ncc_candidates_face_left", {}},
                               {"ncc_candidates_eye_right", {}},  {"ncc_candidates_eye_left", {}},
                               {"peaks_examined", {}},          {"features_tracked_right", {}},
                               {"features_tracked_left", {}},   {"ransac_iterations_right", {}},
                               {"ransac_iterations_left", {}}};
  int searched = 0;
  for (const StageTimes& t : run.frames) {
    if (t.total_ncc_jobs() == 0) continue;
    ++searched;
    const double v[] = {double(t.ncc_jobs[0][0]),       double(t.ncc_jobs[0][1]),
                        double(t.ncc_jobs[1][0]),       double(t.ncc_jobs[1][1]),
                        double(t.ncc_candidates[0][0]), double(t.ncc_candidates[0][1]),
                        double(t.ncc_candidates[1][0]), double(t.ncc_candidates[1][1]),
                        double(t.peaks_examined),       double(t.features_tracked[0]),
                        double(t.features_tracked[1]),  double(t.ransac_iterations[0]),
                        double(t.ransac_iterations[1])};
    for (size_t i = 0; i < counts.size(); ++i) counts[i].v.push_back(v[i]);
  }
  std::printf("\nCounts per frame over the %d frames with NCC jobs:\n"
              "| count | mean | p95 | max |\n|---|---|---|---|\n", searched);
  std::vector<Spread> cs;
  for (const Count& c : counts) {
    cs.push_back(spread(c.v));
    std::printf("| %s | %.0f | %.0f | %.0f |\n", c.name, cs.back().mean, cs.back().p95,
                cs.back().max);
  }

  // By kind of frame: a re-acquisition search costs several tracking frames.
  std::map<std::string, std::vector<double>> by_kind;
  for (const StageTimes& t : run.frames)
    by_kind[frame_kind(t)].push_back((t.total_us() - t.us[kDecode]) / 1000.0);
  std::printf("\nFrame path by kind of frame:\n"
              "| frame kind | frames | mean ms | max ms |\n|---|---|---|---|\n");
  for (const auto& [kind, v] : by_kind) {
    const Spread sp = spread(v);
    std::printf("| %s | %zu | %.1f | %.1f |\n", kind.c_str(), v.size(), sp.mean, sp.max);
  }

  w.begin_object();
  w.key("device").value("cpu");
  w.key("frames").value(static_cast<int>(n));
  w.key("wall_s").value(run.wall_s);
  w.key("stereo_fps").value(n / run.wall_s);
  w.key("note").value(
      "per-frame wall time of each stage on the thread that ran it; decode runs ahead on the "
      "other core (frames in flight) and is not on the frame path; shares are of the frame "
      "path (every stage but decode)");
  w.key("stages_ms_per_frame").begin_object();
  for (int k = 0; k < kPipelineStages; ++k) {
    w.key(pipeline_stage_name(static_cast<PipelineStage>(k))).begin_object();
    w.key("mean").value(st[k].mean);
    if (k != kDecode) w.key("share").value(total_mean > 0 ? st[k].mean / total_mean : 0);
    w.key("p95").value(st[k].p95).key("max").value(st[k].max).end_object();
  }
  w.key("frame_path").begin_object().key("mean").value(total.mean).key("p95").value(total.p95);
  w.key("max").value(total.max).end_object();
  w.end_object();
  w.key("counts_per_search_frame").begin_object();
  w.key("frames").value(searched);
  for (size_t i = 0; i < counts.size(); ++i) {
    w.key(counts[i].name).begin_object().key("mean").value(cs[i].mean).key("p95").value(cs[i].p95);
    w.key("max").value(cs[i].max).end_object();
  }
  w.end_object();
  w.key("frame_kinds").begin_object();
  for (const auto& [kind, v] : by_kind) {
    const Spread sp = spread(v);
    w.key(kind).begin_object().key("frames").value(static_cast<int>(v.size()));
    w.key("mean_ms").value(sp.mean).key("max_ms").value(sp.max).end_object();
  }
  w.end_object();
  w.end_object();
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
  benchmark::RegisterBenchmark("pipeline/cpu/sessions:1/stage_costs", bench_stage_costs)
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
  write_stage_costs(w);
  if (const char* csv = std::getenv("GAZEFLOW_BENCH_STAGE_CSV"); csv && *csv && g_stage_run.ok)
    write_stage_csv(csv);
  w.end_object();
  std::printf("%s\n", w.str().c_str());
  const char* out = std::getenv("GAZEFLOW_BENCH_JSON");
  if (out && *out && (!g_results.empty() || g_stage_run.ok)) {
    if (Status s = write_file_atomic(out, w.str()); !s.ok())
      std::fprintf(stderr, "bench_pipeline: %s\n", s.message().c_str());
    else
      std::printf("wrote %s\n", out);
  }
  std::error_code ec;
  fs::remove_all(g_tmp, ec);
  return 0;
}
