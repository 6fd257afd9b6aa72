// Soak: an hour of simulated driving (scenario `soak`, host/sim/scenario.h) rendered in memory
// frame by frame and tracked through the session graph and FaceTracker exactly as
// `gazeflow run` sets them up (CPU backend, default options, gaze and analytics on). The head
// leaves the image and comes back, hands cover the face, black frames come and go. Measures:
//   - RSS (/proc/self/status VmRSS) and the heap in use, every --sample-every frames;
//   - the texture atlas (live textures, atlas entries) and the face model (features,
//     textures per feature, keyframes, observations) at the same frames, against their bounds;
//   - the rotation reference: the pose error against the simulator's truth in the first
//     model's frame after every re-entry of the head, and the model identity at the end;
//   - success per simulated minute and per condition, re-acquisitions, wall time, fps.
// Prints progress on stderr and the result JSON on stdout; writes it to --out FILE only.
// Not a Google Benchmark (it runs for an hour): a plain program, built by perf/CMakeLists.txt's
// bench_*.cc glob. docs/soak.md.
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/analytics/distraction_monitor.h"
#include "engine/geometry/rotation.h"
#include "graph/locked_kernel.h"
#include "graph/session_graph.h"
#include "graph/tracker_processor.h"
#include "host/io/atomic_file.h"
#include "host/io/json.h"
#include "host/run/run_options.h"
#include "host/run/session_analytics.h"
#include "host/sim/simulator.h"
#include "kernels/kernel_set.h"

namespace gazeflow {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: bench_soak [--minutes M] [--fps F] [--seed N] [--sample-every N] [--in-flight N]\n"
    "                  [--render-threads N] [--max-features N] [--out FILE.json]\n"
    "  --minutes M       simulated minutes of the `soak` scenario (default 60, at most 60)\n"
    "  --fps F           camera frame rate (default 30)\n"
    "  --seed N          simulator seed (default 1)\n"
    "  --sample-every N  RSS / atlas / model sample every N frames (default 300)\n"
    "  --in-flight N     frames between source and sink, as `gazeflow run --in-flight` (4)\n"
    "  --render-threads N  simulators rendering ahead in parallel (default 1; frames identical)\n"
    "  --max-features N  the model's bound, extension.max_features (default: the engine's)\n"
    "  --out FILE.json   also write the result there (nothing is written without it)\n"
    "Renders the frames in memory, tracks them with the session graph and FaceTracker on the\n"
    "CPU backend (the `gazeflow run` defaults), prints progress on stderr and the JSON result\n"
    "on stdout (docs/soak.md).\n";

struct Args {
  double minutes = 60;
  double fps = 30;
  uint32_t seed = 1;
  int sample_every = 300;
  int in_flight = 4;
  int render_threads = 1;
  int max_features = 0;  // 0: the engine's default
  std::string out;
};

// 0 ok, 1 help printed, 2 usage error.
int parse_args(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h" || k == "--list") {
      std::fputs(kUsage, stdout);
      return 1;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "bench_soak: %s needs a value\n%s", k.c_str(), kUsage);
      return 2;
    }
    const std::string v = argv[++i];
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    const bool number = end && *end == '\0' && std::isfinite(x);
    if (k == "--out") {
      a->out = v;
      continue;
    }
    if (!number) {
      std::fprintf(stderr, "bench_soak: %s: not a number: '%s'\n", k.c_str(), v.c_str());
      return 2;
    }
    if (k == "--minutes" && x > 0 && x <= 60) a->minutes = x;
    else if (k == "--fps" && x > 0 && x <= 120) a->fps = x;
    else if (k == "--seed" && x >= 0 && x <= 4294967295.0 && x == std::floor(x)) a->seed = static_cast<uint32_t>(x);
    else if (k == "--sample-every" && x >= 1 && x == std::floor(x)) a->sample_every = static_cast<int>(x);
    else if (k == "--in-flight" && x >= 1 && x <= 64 && x == std::floor(x)) a->in_flight = static_cast<int>(x);
    else if (k == "--render-threads" && x >= 1 && x <= 64 && x == std::floor(x))
      a->render_threads = static_cast<int>(x);
    else if (k == "--max-features" && x >= 1 && x <= 1e6 && x == std::floor(x))
      a->max_features = static_cast<int>(x);
    else {
      std::fprintf(stderr, "bench_soak: bad option or value: %s %s\n%s", k.c_str(), v.c_str(), kUsage);
      return 2;
    }
  }
  return 0;
}

double proc_status_mb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0 && line.size() > n && line[n] == ':')
      return std::atof(line.c_str() + n + 1) / 1024.0;
  return 0;
}

double heap_in_use_mb() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
}

// The kernel everything runs on, counting the atlas: live textures (added - removed) and the
// atlas' entries (the CPU atlas hands out ids 0, 1, ... and reuses freed ones, so its table
// has max id + 1 entries).
class CountingKernel final : public NccKernel {
 public:
  explicit CountingKernel(NccKernel& inner) : inner_(inner) {}
  const char* name() const override { return inner_.name(); }
  Status add_texture(const NccTexture& texture, int* id) override {
    Status s = inner_.add_texture(texture, id);
    if (s.ok()) {
      live_.fetch_add(1);
      adds_.fetch_add(1);
      int e = entries_.load();
      while (*id + 1 > e && !entries_.compare_exchange_weak(e, *id + 1)) {
      }
    }
    return s;
  }
  Status update_texture(int id, const cv::Mat& patch) override {
    Status s = inner_.update_texture(id, patch);
    if (s.ok()) updates_.fetch_add(1);
    return s;
  }
  Status remove_texture(int id) override {
    Status s = inner_.remove_texture(id);
    if (s.ok()) live_.fetch_sub(1);
    return s;
  }
  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& options = {},
             NccMaps* maps = nullptr) override {
    return inner_.run(images, jobs, results, options, maps);
  }
  int live() const { return live_.load(); }
  int entries() const { return entries_.load(); }
  long adds() const { return adds_.load(); }
  long updates() const { return updates_.load(); }

 private:
  NccKernel& inner_;
  std::atomic<int> live_{0}, entries_{0};
  std::atomic<long> adds_{0}, updates_{0};
};

// Truth of the frames in flight (the source runs at most in_flight frames ahead).
class TruthRing {
 public:
  void put(const TruthRow& r) {
    std::lock_guard<std::mutex> l(m_);
    rows_[r.frame % kSize] = r;
  }
  TruthRow get(int frame) const {
    std::lock_guard<std::mutex> l(m_);
    return rows_[frame % kSize];
  }

 private:
  static constexpr int kSize = 256;
  mutable std::mutex m_;
  TruthRow rows_[kSize];
};

// Renders the simulator's frames ahead on `threads` threads, each with its own Simulator
// (same options: render(f) depends on f alone, so the frames are those of one simulator);
// frame f comes from thread f % threads, at most kAhead frames ahead each. Only the frames
// in flight are kept.
class SimSource final : public FrameSource {
 public:
  SimSource(std::vector<std::unique_ptr<Simulator>> sims, TruthRing& truth)
      : sims_(std::move(sims)), truth_(truth), lanes_(sims_.size()) {
    for (size_t w = 0; w < sims_.size(); ++w) threads_.emplace_back([this, w] { render_lane(w); });
  }
  ~SimSource() override {
    for (Lane& l : lanes_) {
      std::lock_guard<std::mutex> g(l.m);
      l.stop = true;
      l.cv.notify_all();
    }
    for (std::thread& t : threads_) t.join();
  }
  bool next(StereoFrame* frame, Status* status) override {
    *status = Status::Ok();
    if (next_ >= frame_count()) return false;
    Lane& l = lanes_[static_cast<size_t>(next_) % lanes_.size()];
    std::unique_lock<std::mutex> g(l.m);
    l.cv.wait(g, [&] { return !l.ready.empty(); });
    Rendered r = std::move(l.ready.front());
    l.ready.pop_front();
    l.cv.notify_all();
    g.unlock();
    truth_.put(r.truth);
    *frame = std::move(r.frame);
    ++next_;
    return true;
  }
  int frame_count() const override { return sims_[0]->frame_count(); }

 private:
  static constexpr size_t kAhead = 2;
  struct Rendered {
    StereoFrame frame;
    TruthRow truth;
  };
  struct Lane {
    std::mutex m;
    std::condition_variable cv;
    std::deque<Rendered> ready;
    bool stop = false;
  };
  void render_lane(size_t w) {
    Simulator& sim = *sims_[w];
    Lane& l = lanes_[w];
    for (int f = static_cast<int>(w); f < sim.frame_count(); f += static_cast<int>(lanes_.size())) {
      Rendered r;  // fresh images: the graph may still hold the previous ones
      sim.render(f, &r.frame.left, &r.frame.right, &r.truth);
      r.frame.index = f;
      r.frame.time_s = sim.time_of(f);
      std::unique_lock<std::mutex> g(l.m);
      l.cv.wait(g, [&] { return l.stop || l.ready.size() < kAhead; });
      if (l.stop) return;
      l.ready.push_back(std::move(r));
      l.cv.notify_all();
    }
  }

  std::vector<std::unique_ptr<Simulator>> sims_;
  TruthRing& truth_;
  std::deque<Lane> lanes_;
  std::vector<std::thread> threads_;
  int next_ = 0;
};

enum Condition { kClear, kMoving, kAway, kHand, kBlackFrame, kConditions };
const char* kConditionNames[kConditions] = {"clear", "leaving_or_returning", "away", "hand",
                                            "black"};

struct Sample {
  int frame = 0;
  double seconds = 0, wall_s = 0, rss_mb = 0, heap_mb = 0;
  int atlas_textures = 0, atlas_entries = 0, bank_slots = 0;
  int features = 0, textures = 0, max_cluster = 0, keyframes = 0, observations = 0;
  int landmarks = 0, feature_ids = 0, extensions = 0, dropped = 0, evicted = 0, models_built = 0;
  std::string state;
};

struct Stat {
  long frames = 0, with_pose = 0, err_n = 0, cur_n = 0;
  double err_sum = 0, err_max = 0, cur_sum = 0, cur_max = 0;
  void add_err(double e) {
    ++err_n;
    err_sum += e;
    err_max = std::max(err_max, e);
  }
  void add_current(double e) {  // against the reference of the model that made the pose
    ++cur_n;
    cur_sum += e;
    cur_max = std::max(cur_max, e);
  }
  double mean_current() const { return cur_n ? cur_sum / cur_n : NAN; }
  double rate() const { return frames ? static_cast<double>(with_pose) / frames : NAN; }
  double mean() const { return err_n ? err_sum / err_n : NAN; }
};

// One departure of the head (lean out, bend down, turn away) and what the tracker made of it.
struct Reentry {
  SceneEvent event;
  int lost_frame = -1;         // first frame without a pose from the event's start
  int poses_while_away = 0;    // poses reported while the head was fully away
  double away_pose_err_max = 0;
  int reacquired_frame = -1;   // first pose after the head started coming back
  int models_before = 0, models_after = 0;
  Stat after;                  // the 2 s from the re-acquisition: pose error, first model's frame
  double first_err = NAN;      // error of the re-acquired pose (first model's frame)
  double first_err_current = NAN;  // ... against the model that made it
  Stat settled;                // success over the 5 s after the head is back (t1)
};

class Soak {
 public:
  Soak(const Args& a, Simulator& sim, const TrackerOptions& tracker_options, CountingKernel& k)
      : args_(a), sim_(sim), options_(tracker_options), kernel_(k) {
    for (const SceneEvent& e : sim.scenario().events()) {
      if (e.departure()) {
        Reentry r;
        r.event = e;
        reentries_.push_back(r);
      }
      event_counts_[static_cast<int>(e.kind)]++;
    }
    const int minutes = static_cast<int>(std::ceil(sim.frame_count() / sim.rig().fps / 60.0 - 1e-9));
    minute_.assign(std::max(1, minutes), Stat{});
    minute_clear_.assign(minute_.size(), Stat{});
    started_ = Clock::now();
  }

  double wall_s() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

  Condition condition(double t) const {
    Condition c = kClear;
    for (const SceneEvent& e : sim_.scenario().events()) {
      if (t < e.t0 || t >= e.t1 + (e.kind == SceneEventKind::kBlack ? 0 : 1e-9)) continue;
      if (e.kind == SceneEventKind::kBlack) return kBlackFrame;
      if (e.departure()) c = std::max(c, t >= e.away0 && t <= e.away1 ? kAway : kMoving);
      else c = std::max(c, kHand);
    }
    return c;
  }

  // After finish(n), on the tracker's thread (prepare/finish are serial, so the model and the
  // bank can be read safely here).
  void observe(const FaceTracker& tracker, const FrameResult& r) {
    const TruthRow truth = truth_ring_.get(r.frame);
    const double t = r.time_s;
    const cv::Matx33d R_true =
        rotation_from_ypr({truth.yaw_deg, truth.pitch_deg, truth.roll_deg});
    if (r.model_created) {
      const FaceModel* m = tracker.model();
      if (first_init_ < 0) {
        first_init_ = r.frame;
        first_ref_ = R_true.t();
        first_centre_ = m->centre_in_cam;
        if (!m->keyframes.empty()) first_key0_ = m->keyframes.front().right_from_model;
      }
      current_ref_ = R_true.t();
      // How far the new model's reference is from the first one's (0 for the first).
      rebuilds_.push_back({r.frame, rotation_angle_deg(current_ref_, first_ref_), lost_run_,
                           truth.yaw_deg, truth.pitch_deg});
    }
    const TrackerStats st = tracker.stats();
    double err = NAN, err_current = NAN;
    if (r.success && first_init_ >= 0) {
      const cv::Matx33d R_est = rotation_from_ypr(r.rotation);
      err = rotation_angle_deg(R_est, R_true * first_ref_);
      err_current = rotation_angle_deg(R_est, R_true * current_ref_);
    }
    lost_run_ = r.success ? 0 : lost_run_ + 1;
    const Condition c = condition(t);
    const bool after_init = first_init_ >= 0;
    if (after_init) {
      Stat& s = cond_[c];
      ++s.frames;
      s.with_pose += r.success;
      if (r.success) s.add_err(err), s.add_current(err_current);
      const size_t mi = std::min(minute_.size() - 1, static_cast<size_t>(t / 60.0));
      ++minute_[mi].frames;
      minute_[mi].with_pose += r.success;
      if (r.success) minute_[mi].add_err(err), minute_[mi].add_current(err_current);
      if (c == kClear) {
        ++minute_clear_[mi].frames;
        minute_clear_[mi].with_pose += r.success;
        if (r.success) minute_clear_[mi].add_err(err), minute_clear_[mi].add_current(err_current);
      }
      if (r.success) {
        cur_err_.add_err(err_current);
        if (err_current > 10) ++wrong_poses_;
      }
    }
    for (Reentry& e : reentries_) {
      const SceneEvent& ev = e.event;
      if (t < ev.t0 - 1e-9 || t > ev.t1 + 10) continue;
      if (t <= ev.away0 && e.lost_frame < 0 && !r.success) e.lost_frame = r.frame;
      if (e.models_before == 0 && t >= ev.t0) e.models_before = st.models_built;
      if (t >= ev.away0 && t <= ev.away1 && r.success) {
        ++e.poses_while_away;
        e.away_pose_err_max = std::max(e.away_pose_err_max, err_current);
      }
      if (t > ev.away1 && e.reacquired_frame < 0 && r.success) {
        e.reacquired_frame = r.frame;
        e.first_err = err;
        e.first_err_current = err_current;
        e.models_after = st.models_built;
      }
      if (e.reacquired_frame >= 0 && r.success &&
          r.frame < e.reacquired_frame + 2.0 * sim_.rig().fps)
        e.after.add_err(err), e.after.add_current(err_current);
      if (t >= ev.t1 && t < ev.t1 + 5) {
        ++e.settled.frames;
        e.settled.with_pose += r.success;
      }
    }
    ++frames_;
    processed_s_ = t;
    if (r.frame % args_.sample_every == 0 || r.frame + 1 == sim_.frame_count()) sample(tracker, r);
    // A checkpoint of the result every 5 simulated minutes ("complete": false), so that an
    // interrupted hour still leaves its curve behind.
    const int every = static_cast<int>(std::lround(300 * sim_.rig().fps));
    if (!args_.out.empty() && r.frame > 0 && r.frame % every == 0) {
      json::JsonWriter w;
      finish(tracker, Status::Ok(), Status::Ok(), Status::Ok(), wall_s(), false, &w);
      if (Status s = write_file_atomic(args_.out, w.str()); !s.ok())
        std::fprintf(stderr, "bench_soak: checkpoint: %s\n", s.message().c_str());
    }
  }

  // The sink: analytics as `gazeflow run` feeds them, progress.
  Status on_result(const FrameResult& r) {
    if (!monitor_)
      if (Status s = DistractionMonitor::Create(AnalyticsOptions{}, {}, &monitor_); !s.ok()) return s;
    events_.clear();
    if (Status s = monitor_->add(gaze_sample(r), &events_, nullptr); !s.ok()) return s;
    analytics_events_ += static_cast<long>(events_.size());
    const double w = wall_s();
    if (w - last_progress_ >= 20 || r.frame + 1 == sim_.frame_count()) {
      last_progress_ = w;
      const double done = (r.frame + 1.0) / sim_.frame_count();
      Sample s;
      {
        std::lock_guard<std::mutex> l(samples_mutex_);
        if (!samples_.empty()) s = samples_.back();
      }
      std::fprintf(stderr,
                   "soak: %5.1f/%.1f min  frame %d/%d  %.1f fps  rss %.1f MB  atlas %d  "
                   "features %d  models %d  %s  eta %.0f min\n",
                   r.time_s / 60, sim_.frame_count() / sim_.rig().fps / 60, r.frame + 1,
                   sim_.frame_count(), (r.frame + 1) / std::max(1e-9, w), s.rss_mb,
                   s.atlas_textures, s.features, s.models_built, tracker_state_name(r.state),
                   w / done * (1 - done) / 60);
    }
    return Status::Ok();
  }

  int feature_bound() const {
    return std::max(options_.extension.max_features,
                    options_.grid_cells * options_.grid_cells * options_.corners_per_cell +
                        options_.extension.max_new_features);
  }

  void sample(const FaceTracker& tracker, const FrameResult& r) {
    Sample s;
    s.frame = r.frame;
    s.seconds = r.time_s;
    s.wall_s = wall_s();
    s.rss_mb = proc_status_mb("VmRSS");
    s.heap_mb = heap_in_use_mb();
    s.atlas_textures = kernel_.live();
    s.atlas_entries = kernel_.entries();
    s.bank_slots = tracker.texture_bank().slots();
    const TrackerStats st = tracker.stats();
    s.extensions = st.extensions;
    s.dropped = st.dropped;
    s.evicted = st.evicted;
    s.models_built = st.models_built;
    s.state = tracker_state_name(tracker.state());
    if (const FaceModel* m = tracker.model()) {
      s.features = static_cast<int>(m->features.size());
      for (const Feature& f : m->features) {
        s.textures += static_cast<int>(f.cluster.size());
        s.max_cluster = std::max(s.max_cluster, static_cast<int>(f.cluster.size()));
        s.feature_ids = std::max(s.feature_ids, f.id + 1);
      }
      s.keyframes = static_cast<int>(m->keyframes.size());
      for (const Keyframe& k : m->keyframes) s.observations += static_cast<int>(k.observations.size());
      s.landmarks = static_cast<int>(m->landmarks.size());
    }
    // Bounds (engine options), none growing with the session: a cluster holds at most
    // reregister.max_cluster textures, each with one atlas slot per camera, plus the two
    // eyes' textures in both cameras; the model holds at most feature_bound() features
    // (extension.max_features, or a creation and one extension if that is more); BA adds
    // keyframes up to ba.max_keyframes and each extension view that still has features one.
    const int max_cluster = options_.reregister.max_cluster;
    const int features = feature_bound();
    const bool ok = s.max_cluster <= max_cluster && s.features <= features &&
                    s.bank_slots <= 2 * max_cluster * features &&
                    s.atlas_textures <= 2 * max_cluster * features + 4 &&
                    s.atlas_textures <= s.bank_slots + 4 &&
                    s.keyframes <= options_.ba.max_keyframes + features &&
                    s.observations <= 2 * s.features * std::max(1, s.keyframes);
    if (!ok) ++bound_violations_;
    std::lock_guard<std::mutex> l(samples_mutex_);  // the sink reads the last one
    samples_.push_back(s);
  }

  // The result document; `complete` false for a checkpoint taken during the run (on the
  // tracker's thread, after a finish()).
  void finish(const FaceTracker& tracker, const Status& graph_status, const Status& end_status,
              const Status& released, double wall_total, bool complete, json::JsonWriter* w) {
    const TrackerStats st = tracker.stats();
    const FaceModel* m = tracker.model();
    std::vector<Sample> samples;
    {
      std::lock_guard<std::mutex> l(samples_mutex_);
      samples = samples_;
    }
    w->begin_object();
    w->key("what").value("bench_soak: scenario soak rendered in memory, SessionGraph + FaceTracker, CPU backend");
    w->key("complete").value(complete);
    w->key("minutes").value(args_.minutes);
    w->key("fps").value(sim_.rig().fps);
    w->key("seed").value(static_cast<int64_t>(args_.seed));
    w->key("render_threads").value(static_cast<int64_t>(args_.render_threads));
    w->key("frames").value(static_cast<int64_t>(frames_));
    w->key("frame_count").value(sim_.frame_count());
    w->key("image").value(std::to_string(sim_.rig().image_width) + "x" +
                          std::to_string(sim_.rig().image_height));
    w->key("wall_s").value(wall_total);
    w->key("fps_processed").value(frames_ / std::max(1e-9, wall_total));
    w->key("error").value(!graph_status.ok() ? graph_status.message()
                          : !end_status.ok() ? end_status.message()
                                             : std::string());
    w->key("scenario_events").begin_object();
    for (int k = 0; k <= static_cast<int>(SceneEventKind::kBlack); ++k)
      w->key(scene_event_name(static_cast<SceneEventKind>(k))).value(event_counts_[k]);
    w->end_object();

    // RSS.
    const double warm_s = std::min(300.0, 0.1 * sim_.frame_count() / sim_.rig().fps);
    const Sample* first = samples.empty() ? nullptr : &samples.front();
    const Sample* warm = first;
    for (const Sample& s : samples)
      if (s.seconds <= warm_s + 1e-9) warm = &s;
    const Sample* last = samples.empty() ? nullptr : &samples.back();
    double rss_max = 0, heap_max = 0;
    for (const Sample& s : samples) rss_max = std::max(rss_max, s.rss_mb), heap_max = std::max(heap_max, s.heap_mb);
    w->key("rss").begin_object();
    if (first) {
      w->key("start_mb").value(first->rss_mb);
      w->key("warm_up_s").value(warm->seconds);
      w->key("after_warm_up_mb").value(warm->rss_mb);
      w->key("end_mb").value(last->rss_mb);
      w->key("max_mb").value(rss_max);
      w->key("vm_hwm_mb").value(proc_status_mb("VmHWM"));
      w->key("growth_after_warm_up_mb").value(last->rss_mb - warm->rss_mb);
      const double hours = (last->seconds - warm->seconds) / 3600;
      w->key("growth_mb_per_sim_hour").value(hours > 0 ? (last->rss_mb - warm->rss_mb) / hours : NAN);
      w->key("heap_after_warm_up_mb").value(warm->heap_mb);
      w->key("heap_end_mb").value(last->heap_mb);
      w->key("heap_max_mb").value(heap_max);
    }
    w->end_object();

    // Atlas and model against their bounds.
    int atlas_max = 0, entries_max = 0, features_max = 0, textures_max = 0, cluster_max = 0,
        keyframes_max = 0, obs_max = 0;
    for (const Sample& s : samples) {
      atlas_max = std::max(atlas_max, s.atlas_textures);
      entries_max = std::max(entries_max, s.atlas_entries);
      features_max = std::max(features_max, s.features);
      textures_max = std::max(textures_max, s.textures);
      cluster_max = std::max(cluster_max, s.max_cluster);
      keyframes_max = std::max(keyframes_max, s.keyframes);
      obs_max = std::max(obs_max, s.observations);
    }
    w->key("bounds").begin_object();
    w->key("max_cluster").value(options_.reregister.max_cluster);
    w->key("atlas_slots_per_texture").value(2);
    w->key("eye_textures").value(4);
    w->key("initial_features_max").value(options_.grid_cells * options_.grid_cells * options_.corners_per_cell);
    w->key("features_per_extension_max").value(options_.extension.max_new_features);
    w->key("max_features").value(options_.extension.max_features);
    w->key("features_max").value(feature_bound());
    w->key("ba_max_keyframes").value(options_.ba.max_keyframes);
    w->key("rule").value(
        "max_cluster <= max_cluster; features <= features_max = max(max_features, "
        "initial_features_max + features_per_extension_max); bank_slots <= 2 x max_cluster x "
        "features_max; atlas_textures <= bank_slots + eye_textures (between frames); keyframes "
        "<= ba_max_keyframes + features_max; observations <= 2 x features x keyframes");
    w->key("samples_violating").value(bound_violations_);
    w->key("max_seen").begin_object();
    w->key("atlas_textures").value(atlas_max);
    w->key("atlas_entries").value(entries_max);
    w->key("features").value(features_max);
    w->key("textures").value(textures_max);
    w->key("max_cluster").value(cluster_max);
    w->key("keyframes").value(keyframes_max);
    w->key("observations").value(obs_max);
    w->end_object();
    if (complete) w->key("atlas_after_release").value(kernel_.live());
    else w->key("atlas_after_release").null();
    w->key("release_status").value(released.ok() ? std::string("ok") : released.message());
    w->key("atlas_adds").value(static_cast<int64_t>(kernel_.adds()));
    w->key("atlas_updates").value(static_cast<int64_t>(kernel_.updates()));
    w->end_object();

    // Tracker counters and the rotation reference.
    w->key("tracker").begin_object();
    w->key("init_frame").value(st.init_frame);
    w->key("models_built").value(st.models_built);
    w->key("models").begin_array();
    for (const Created& c : rebuilds_) {
      w->begin_object();
      w->key("frame").value(c.frame);
      w->key("seconds").value(c.frame / sim_.rig().fps);
      w->key("reference_offset_deg").value(c.offset_deg);
      w->key("lost_frames_before").value(c.lost_before);
      w->key("true_yaw_deg").value(c.yaw_deg);
      w->key("true_pitch_deg").value(c.pitch_deg);
      w->end_object();
    }
    w->end_array();
    w->key("rebuild_after_frames").value(options_.state.rebuild_after);
    w->key("losses").value(st.losses);
    w->key("reacquired").value(st.reacquired);
    w->key("reacquired_at_detection").value(st.reacquired_at_detection);
    w->key("frames_with_pose").value(st.frames_with_pose);
    w->key("extensions").value(st.extensions);
    w->key("dropped").value(st.dropped);
    w->key("evicted").value(st.evicted);
    w->key("ba_runs").value(st.ba.runs);
    w->key("ba_keyframes").value(st.ba.keyframes);
    w->key("analytics_events").value(static_cast<int64_t>(analytics_events_));
    w->end_object();

    const bool same_model = m && m->init_frame == first_init_ && st.models_built == 1;
    const double centre_moved = m ? cv::norm(m->centre_in_cam - first_centre_) : NAN;
    double key0_rot = NAN, key0_t = NAN;
    if (m && !m->keyframes.empty()) {
      key0_rot = rotation_angle_deg(m->keyframes.front().right_from_model.R, first_key0_.R);
      key0_t = cv::norm(m->keyframes.front().right_from_model.t - first_key0_.t);
    }
    // Re-entries.
    Stat all_after;
    double worst_after = 0;
    int not_reacquired = 0, poses_out = 0, poses_turned = 0, rebuilt = 0, wrong_first = 0;
    int reentries = 0;
    for (const Reentry& e : reentries_) {
      if (!over(e)) continue;
      ++reentries;
      if (e.reacquired_frame < 0) ++not_reacquired;
      (e.event.kind == SceneEventKind::kTurnAway ? poses_turned : poses_out) += e.poses_while_away;
      if (e.models_after > e.models_before) ++rebuilt;
      if (e.first_err_current > 10) ++wrong_first;
      if (e.after.err_n) {
        all_after.err_sum += e.after.err_sum;
        all_after.err_n += e.after.err_n;
        worst_after = std::max(worst_after, e.after.err_max);
      }
    }
    const double final_clear_err = minute_clear_.empty() ? NAN : minute_clear_.back().mean();
    w->key("rotation_reference").begin_object();
    w->key("definition").value(
        "error(f) = angle(R_est(f), R_true(f) * R_true(init)^T): the reported rotation against "
        "the simulator's head rotation expressed in the frame of the first model (created at "
        "init, where R_est = I). A replaced or shifted reference shows as a jump in it.");
    w->key("first_model_init_frame").value(first_init_);
    w->key("final_model_init_frame").value(m ? m->init_frame : -1);
    w->key("same_model_at_end").value(same_model);
    w->key("model_centre_moved_mm").value(centre_moved);
    w->key("creation_keyframe_rotation_change_deg").value(key0_rot);
    w->key("creation_keyframe_translation_change_mm").value(key0_t);
    w->key("reentries").value(reentries);
    w->key("reentries_not_reacquired").value(not_reacquired);
    w->key("reentries_with_new_model").value(rebuilt);
    // Out of both images nothing can be tracked: any pose there is wrong. Turned away past
    // 90 deg the back of the head is in view; an extended model may track it (see the error).
    w->key("poses_while_head_out_of_image").value(poses_out);
    w->key("poses_while_turned_away").value(poses_turned);
    w->key("reentries_first_pose_over_10deg").value(wrong_first);
    w->key("mean_error_2s_after_reentry_deg").value(all_after.mean());
    w->key("max_error_2s_after_reentry_deg").value(worst_after);
    w->key("mean_error_clear_first_minute_deg").value(minute_clear_.empty() ? NAN : minute_clear_.front().mean());
    w->key("mean_error_clear_last_minute_deg").value(final_clear_err);
    w->key("poses_over_10deg_current_model").value(static_cast<int64_t>(wrong_poses_));
    w->key("mean_error_current_model_deg").value(cur_err_.mean());
    w->key("max_error_current_model_deg").value(cur_err_.err_n ? cur_err_.err_max : NAN);
    w->end_object();

    w->key("conditions").begin_object();
    for (int c = 0; c < kConditions; ++c) {
      w->key(kConditionNames[c]).begin_object();
      w->key("frames").value(static_cast<int64_t>(cond_[c].frames));
      w->key("with_pose").value(static_cast<int64_t>(cond_[c].with_pose));
      w->key("success_rate").value(cond_[c].rate());
      w->key("mean_error_deg").value(cond_[c].mean());
      w->key("max_error_deg").value(cond_[c].err_n ? cond_[c].err_max : NAN);
      w->key("mean_error_current_model_deg").value(cond_[c].mean_current());
      w->key("max_error_current_model_deg").value(cond_[c].cur_n ? cond_[c].cur_max : NAN);
      w->end_object();
    }
    w->end_object();

    w->key("minutes_table").begin_array();
    for (size_t i = 0; i < minute_.size(); ++i) {
      w->begin_object();
      w->key("minute").value(static_cast<int>(i));
      w->key("frames").value(static_cast<int64_t>(minute_[i].frames));
      w->key("success_rate").value(minute_[i].rate());
      w->key("clear_success_rate").value(minute_clear_[i].rate());
      w->key("clear_mean_error_deg").value(minute_clear_[i].mean());
      w->key("clear_mean_error_current_model_deg").value(minute_clear_[i].mean_current());
      w->key("max_error_deg").value(minute_[i].err_n ? minute_[i].err_max : NAN);
      w->key("max_error_current_model_deg").value(minute_[i].cur_n ? minute_[i].cur_max : NAN);
      w->end_object();
    }
    w->end_array();

    w->key("reentry_table").begin_array();
    for (const Reentry& e : reentries_) {
      if (!over(e)) continue;
      w->begin_object();
      w->key("kind").value(scene_event_name(e.event.kind));
      w->key("t0_s").value(e.event.t0);
      w->key("away_s").value(e.event.away1 - e.event.away0);
      w->key("back_s").value(e.event.t1);
      w->key("lost_frame").value(e.lost_frame);
      w->key("poses_while_away").value(e.poses_while_away);
      w->key("max_error_while_away_current_model_deg").value(e.poses_while_away ? e.away_pose_err_max : NAN);
      w->key("reacquired_frame").value(e.reacquired_frame);
      w->key("reacquired_after_back_s").value(
          e.reacquired_frame >= 0 ? e.reacquired_frame / sim_.rig().fps - e.event.t1 : NAN);
      w->key("new_model").value(e.models_after > e.models_before);
      w->key("first_error_deg").value(e.first_err);
      w->key("mean_error_2s_deg").value(e.after.mean());
      w->key("max_error_2s_deg").value(e.after.err_n ? e.after.err_max : NAN);
      w->key("first_error_current_model_deg").value(e.first_err_current);
      w->key("mean_error_2s_current_model_deg").value(e.after.mean_current());
      w->key("success_5s_after_back").value(e.settled.rate());
      w->end_object();
    }
    w->end_array();

    w->key("samples").begin_array();
    for (const Sample& s : samples) {
      w->begin_object();
      w->key("frame").value(s.frame);
      w->key("seconds").value(s.seconds);
      w->key("wall_s").value(s.wall_s);
      w->key("rss_mb").value(s.rss_mb);
      w->key("heap_mb").value(s.heap_mb);
      w->key("atlas_textures").value(s.atlas_textures);
      w->key("atlas_entries").value(s.atlas_entries);
      w->key("bank_slots").value(s.bank_slots);
      w->key("features").value(s.features);
      w->key("textures").value(s.textures);
      w->key("max_cluster").value(s.max_cluster);
      w->key("keyframes").value(s.keyframes);
      w->key("observations").value(s.observations);
      w->key("landmarks").value(s.landmarks);
      w->key("feature_ids").value(s.feature_ids);
      w->key("extensions").value(s.extensions);
      w->key("dropped").value(s.dropped);
      w->key("evicted").value(s.evicted);
      w->key("models_built").value(s.models_built);
      w->key("state").value(s.state);
      w->end_object();
    }
    w->end_array();
    w->end_object();
  }

  TruthRing& truth_ring() { return truth_ring_; }

  // A departure whose 5 s after the head is back have been tracked (all of them at the end
  // but one too close to it).
  bool over(const Reentry& e) const { return e.event.t1 + 5 <= processed_s_ + 1e-9; }

 private:
  const Args& args_;
  Simulator& sim_;
  TrackerOptions options_;
  CountingKernel& kernel_;
  TruthRing truth_ring_;
  Clock::time_point started_;
  double last_progress_ = -1e9;
  long frames_ = 0;
  double processed_s_ = 0;  // time of the last frame observed
  int first_init_ = -1;
  cv::Matx33d first_ref_ = cv::Matx33d::eye(), current_ref_ = cv::Matx33d::eye();
  cv::Vec3d first_centre_{0, 0, 0};
  Pose first_key0_;
  struct Created {
    int frame;
    double offset_deg;  // its reference against the first model's
    int lost_before;    // frames without a pose just before it
    double yaw_deg, pitch_deg;  // the head's true rotation when it was built
  };
  std::vector<Created> rebuilds_;
  int lost_run_ = 0;
  Stat cond_[kConditions];
  std::vector<Stat> minute_, minute_clear_;
  Stat cur_err_;
  long wrong_poses_ = 0;
  std::vector<Reentry> reentries_;
  int event_counts_[6] = {0, 0, 0, 0, 0, 0};
  std::mutex samples_mutex_;
  std::vector<Sample> samples_;
  int bound_violations_ = 0;
  std::unique_ptr<DistractionMonitor> monitor_;
  std::vector<Event> events_;
  long analytics_events_ = 0;
};

// TrackerProcessor with an observer after each finish (same thread, frame order).
class SoakProcessor final : public FrameProcessor {
 public:
  SoakProcessor(TrackerProcessor& inner, Soak& soak) : inner_(inner), soak_(soak) {}
  Status prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* request) override {
    return inner_.prepare(frame, kernel, request);
  }
  Status finish(const StereoFrame& frame, NccKernel& kernel, const TrackRequest& request,
                std::span<const NccResult> results, FrameResult* result) override {
    Status s = inner_.finish(frame, kernel, request, results, result);
    if (s.ok()) soak_.observe(inner_.tracker(), *result);
    return s;
  }
  std::shared_ptr<BackgroundJob> take_background_job() override {
    return inner_.take_background_job();
  }

 private:
  TrackerProcessor& inner_;
  Soak& soak_;
};

int run(const Args& args) {
  SimOptions so;
  so.scenario = "soak";
  so.seconds = std::max(1.5, args.minutes * 60);
  so.fps = args.fps;
  so.seed = args.seed;
  std::unique_ptr<Simulator> sim;
  if (Status s = Simulator::Create(so, &sim); !s.ok()) {
    std::fprintf(stderr, "bench_soak: %s\n", s.message().c_str());
    return 1;
  }
  RunOptions ro;
  ro.backend = Backend::kCpu;
  ro.in_flight = args.in_flight;
  KernelSet kernels;
  KernelSetOptions ko;
  ko.backend = Backend::kCpu;
  if (Status s = make_kernel_set(ko, &kernels); !s.ok()) {
    std::fprintf(stderr, "bench_soak: %s\n", s.message().c_str());
    return 1;
  }
  std::fprintf(stderr, "%s\n", kernels.log.c_str());
  TrackerOptions tracker = tracker_options(ro);
  tracker.gaze.zones = sim->zones();  // the session's zones.yml would be the default cabin
  if (args.max_features > 0) tracker.extension.max_features = args.max_features;
  CountingKernel counting(*kernels.ncc);
  LockedProjectionKernel projections(*kernels.projections);
  std::unique_ptr<TrackerProcessor> processor;
  if (Status s = TrackerProcessor::Create(sim->rig(), tracker, ro.gaze ? &projections : nullptr,
                                          &processor);
      !s.ok()) {
    std::fprintf(stderr, "bench_soak: %s\n", s.message().c_str());
    return 1;
  }
  Soak soak(args, *sim, tracker, counting);
  std::vector<std::unique_ptr<Simulator>> renderers;
  for (int k = 0; k < args.render_threads; ++k) {
    std::unique_ptr<Simulator> r;
    if (Status s = Simulator::Create(so, &r); !s.ok()) {
      std::fprintf(stderr, "bench_soak: %s\n", s.message().c_str());
      return 1;
    }
    renderers.push_back(std::move(r));
  }
  SimSource source(std::move(renderers), soak.truth_ring());
  SoakProcessor soak_processor(*processor, soak);
  std::fprintf(stderr, "soak: %d frames (%.1f simulated min at %.0f fps), %zu scripted events\n",
               sim->frame_count(), sim->frame_count() / args.fps / 60, args.fps,
               sim->scenario().events().size());

  Status end_status;
  const auto t0 = Clock::now();
  Status graph_status;
  {
    SessionGraph graph(counting, graph_options(ro, 1));
    SessionSpec spec;
    spec.source = &source;
    spec.processor = &soak_processor;
    spec.on_result = [&soak](const FrameResult& r) { return soak.on_result(r); };
    spec.on_end = [&end_status](const Status& s) { end_status = s; };
    graph.add_session(std::move(spec));
    graph_status = graph.run();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const Status released = processor->tracker().release(counting);
  json::JsonWriter w;
  soak.finish(processor->tracker(), graph_status, end_status, released, wall, true, &w);
  const std::string doc = w.str();
  std::fwrite(doc.data(), 1, doc.size(), stdout);
  if (!args.out.empty()) {
    if (Status s = write_file_atomic(args.out, doc); !s.ok()) {
      std::fprintf(stderr, "bench_soak: %s\n", s.message().c_str());
      return 1;
    }
    std::fprintf(stderr, "soak: wrote %s\n", args.out.c_str());
  }
  return graph_status.ok() && end_status.ok() ? 0 : 1;
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) {
  gazeflow::Args args;
  const int p = gazeflow::parse_args(argc, argv, &args);
  if (p == 1) return 0;
  if (p == 2) return 2;
  return gazeflow::run(args);
}
