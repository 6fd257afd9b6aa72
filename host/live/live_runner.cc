// gazeflow live: capture threads -> FrameFeed -> SessionGraph (push mode) -> CSV + MQTT.
#include "host/live/live_runner.h"

#include "host/io/output_files.h"

#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "graph/frame_feed.h"
#include "graph/locked_kernel.h"
#include "graph/session_graph.h"
#include "graph/tracker_processor.h"
#include "host/io/atomic_file.h"
#include "host/live/mqtt_publisher.h"
#include "host/live/rig_capture.h"
#include "host/live/sim_rig_cache.h"
#include "host/live/web_server.h"
#include "host/run/interrupt.h"
#include "host/run/session_output.h"
#include "host/run/session_runner.h"

namespace gazeflow {
namespace {

using Clock = LiveClock;

// How long the end of a run waits for the broker to acknowledge the last events and statuses.
constexpr double kFlushTimeoutS = 10;
// Setup: how long a rig's connection, and then its first status (the broker's answer to it),
// may take before the run goes on without knowing (docs/live.md, "A refused login").
constexpr double kSetupAnswerS = 3;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string replace_rig(std::string s, const std::string& rig) {
  for (size_t p; (p = s.find("{rig}")) != std::string::npos;) s.replace(p, 5, rig);
  return s;
}

struct LiveRig {
  explicit LiveRig(int queue) : feed(queue) {}

  RigSpec spec;
  LiveRigReport* report = nullptr;
  std::unique_ptr<RigCapture> capture;
  FrameFeed feed;
  std::unique_ptr<TrackerProcessor> processor;
  std::unique_ptr<NccKernel> ncc;  // the rig's own kernels (CPU), else null: shared
  std::unique_ptr<ProjectionKernel> projections;
  SessionOutput output;
  std::unique_ptr<MqttPublisher> mqtt;
  std::string topic_pose, topic_event, topic_status;
  bool running = false;  // opened and added to the graph
  Status failure;        // why it could not run / stopped

  // Capture side.
  std::mutex times_mutex;
  std::deque<std::pair<int, Clock::time_point>> captured_at;  // delivered, not yet resulted
  std::atomic<int64_t> captured{0};
  std::atomic<int64_t> last_capture_ns{-1};  // since the run's start
  std::atomic<bool> capture_ended{false};
  // Result side (the session's sink, in frame order).
  std::optional<Clock::time_point> current_capture;  // of the row being written
  LatencyStats latency;
  std::atomic<int64_t> processed{0};
  std::atomic<int> last_frame{-1};
  std::atomic<int> tracker_state{0};
  std::atomic<bool> session_ended{false};
  Status end_status;
  Clock::time_point started, ended;
  // Supervisor side.
  std::string state = "starting";
  int stalls = 0;
  int64_t processed_at_status = 0;
  Clock::time_point status_at;
  RigStatus last_status;
};

RigStatus make_status(LiveRig& r, double period_s, bool take_recent) {
  RigStatus s;
  s.rig = r.spec.name;
  s.state = r.state;
  const int64_t processed = r.processed.load();
  s.fps = period_s > 0 ? (processed - r.processed_at_status) / period_s : 0;
  if (take_recent) r.processed_at_status = processed;
  s.captured = r.captured.load();
  s.processed = processed;
  s.dropped = r.feed.dropped();
  s.unpaired = r.capture ? r.capture->unpaired() : 0;
  s.stalls = r.stalls;
  s.frame = r.last_frame.load();
  s.tracker = s.frame >= 0 ? tracker_state_name(static_cast<TrackerState>(r.tracker_state.load())) : "";
  s.latency = take_recent ? r.latency.take_recent() : r.last_status.latency;
  s.latency_total = r.latency.total();
  if (r.mqtt) {
    const MqttStats m = r.mqtt->stats();
    s.mqtt_dropped = m.dropped_offline;
    s.mqtt_denied = m.denied;
    s.mqtt_queued = m.queued;
  }
  // end_status is written by the session's on_end before session_ended is set.
  if (!r.failure.ok()) s.error = r.failure.message();
  else if (r.session_ended && !r.end_status.ok()) s.error = r.end_status.message();
  return s;
}

void publish_status(LiveRig& r, const RigStatus& s) {
  r.last_status = s;
  if (r.mqtt) (void)r.mqtt->publish(r.topic_status, status_json(s), 1, true);
}

Status write_live_json(const std::string& path, const RigStatus& s) {
  nlohmann::json j = nlohmann::json::parse(status_json(s));
  j.erase("time_ms");
  j.erase("fps");
  return write_file_atomic(path, j.dump(2) + "\n");
}

}  // namespace

Status LiveOptions::Check() const {
  if (out_dir.empty()) return Status::Error("an output directory is needed (-o OUT)");
  if (pose_qos < 0 || pose_qos > 1) return Status::Error("--pose-qos must be 0 or 1");
  if (!(duration_s >= 0)) return Status::Error("--duration must be >= 0");
  if (!(stall_after_s > 0)) return Status::Error("--stall-after must be > 0");
  if (!(status_every_s > 0)) return Status::Error("--status-every must be > 0");
  if (queue < 1) return Status::Error("--queue must be at least 1");
  if (http_port < -1 || http_port > 65535) return Status::Error("--http must be a port in [0, 65535]");
  if (topic_root.empty() || topic_root.find_first_of("+#") != std::string::npos ||
      topic_root.back() == '/')
    return Status::Error("--topic-root must be a topic without wildcards or a trailing '/'");
  return run.Check();
}

Status run_live(std::vector<RigSpec> specs, const LiveOptions& options, KernelSet& kernels,
                std::vector<LiveRigReport>* reports) {
  if (Status s = options.Check(); !s.ok()) return s;
  if (Status s = check_rig_names(specs); !s.ok()) return s;
  auto log = [&](const std::string& line) {
    if (options.log) options.log(line);
  };
  reports->assign(specs.size(), LiveRigReport{});
  const TrackerOptions tracker = tracker_options(options.run);
  LockedProjectionKernel shared_projections(*kernels.projections);
  const bool own_kernels = kernels.make_session_ncc && kernels.make_session_projections;
  const std::string cache = options.sim_cache.empty() ? default_sim_cache() : options.sim_cache;

  std::vector<std::unique_ptr<LiveRig>> rigs;
  for (size_t i = 0; i < specs.size(); ++i) {
    auto r = std::make_unique<LiveRig>(options.queue);
    r->spec = specs[i];
    r->report = &(*reports)[i];
    r->report->name = r->spec.name;
    r->report->argument = r->spec.argument;
    r->report->out_dir = options.out_dir + "/" + r->spec.name;
    const std::string root = options.topic_root + "/" + r->spec.name;
    r->topic_pose = root + "/pose";
    r->topic_event = root + "/event";
    r->topic_status = root + "/status";
    rigs.push_back(std::move(r));
  }

  // The broker first, so that a rig that fails to open is reported there too.
  for (auto& r : rigs) {
    if (options.mqtt_url.empty()) break;
    MqttOptions m;
    if (Status s = parse_mqtt_url(options.mqtt_url, &m); !s.ok()) return s;
    m.credentials_file = replace_rig(
        r->spec.credentials.empty() ? options.credentials : r->spec.credentials, r->spec.name);
    m.ca_file = options.ca_file;
    m.client_id = "gazeflow-" + r->spec.name;
    m.will_topic = r->topic_status;
    m.will_payload = nlohmann::json{{"rig", r->spec.name}, {"state", "offline"}}.dump();
    // A lab broker that restarts should see its rigs again within seconds.
    m.reconnect_min_s = 1;
    m.reconnect_max_s = 4;
    m.log = [log, rig = r->spec.name](const std::string& line) { log("rig " + rig + ": " + line); };
    if (Status s = MqttPublisher::Create(m, &r->mqtt); !s.ok())
      return Status::Error("rig " + r->spec.name + ": " + s.message());
  }
  // A refusal (wrong password, a client the broker does not accept) is a setup error: stop
  // before anything runs. So is a broker that denies the rig its retained status, the first
  // QoS 1 message (under the lab ACL: a login that is not the rig's name): such a rig could
  // publish nothing. An absent broker is retried while the rigs record locally.
  for (auto& r : rigs) {
    if (!r->mqtt) continue;
    const std::string credentials = replace_rig(
        r->spec.credentials.empty() ? options.credentials : r->spec.credentials, r->spec.name);
    switch (r->mqtt->wait_connected(kSetupAnswerS)) {
      case MqttConnectOutcome::kConnected: break;
      case MqttConnectOutcome::kRefused:
        return Status::Error("rig " + r->spec.name + ": " + r->mqtt->last_error() + " (credentials " +
                             credentials + ")");
      case MqttConnectOutcome::kUnreachable:
        log("rig " + r->spec.name + ": no broker yet (" + r->mqtt->last_error() +
            "); recording locally and retrying");
        continue;
    }
    r->last_status = make_status(*r, 0, true);
    switch (r->mqtt->publish_confirmed(r->topic_status, status_json(r->last_status), true, kSetupAnswerS)) {
      case MqttPublishOutcome::kAccepted: break;
      case MqttPublishOutcome::kDenied:
        return Status::Error("rig " + r->spec.name + ": " + r->mqtt->last_denial() + " (credentials " +
                             credentials + "; the lab ACL lets a user publish only under " +
                             options.topic_root + "/<its username>/)");
      case MqttPublishOutcome::kNoAnswer:
        log("rig " + r->spec.name + ": no answer from the broker to the first status yet; going on");
        break;
    }
  }

  // The instructor page: it needs only the broker's WebSocket listener and the topic root.
  std::unique_ptr<WebPageServer> page;
  if (options.http_port >= 0) {
    WebPageOptions w;
    w.bind = options.http_bind;
    w.port = options.http_port;
    w.topic_root = options.topic_root;
    w.broker_ws = options.broker_ws;
    if (w.broker_ws.empty()) {
      MqttOptions m;
      const bool known = !options.mqtt_url.empty() && parse_mqtt_url(options.mqtt_url, &m).ok();
      w.broker_ws = std::string(m.tls ? "wss://" : "ws://") + (known ? m.host : "127.0.0.1") + ":9001";
    }
    if (Status s = WebPageServer::Start(w, &page); !s.ok()) return s;
    log("instructor page: http://" + options.http_bind + ":" + std::to_string(page->port()) +
        "/ (broker " + w.broker_ws + ")");
  }

  // Open the rigs: render sim:// ones (once, cached), load recordings, open cameras.
  for (auto& rp : rigs) {
    LiveRig& r = *rp;
    Status s;
    if (r.spec.kind == RigSpec::Kind::kSim) {
      log("rig " + r.spec.name + ": preparing " + r.spec.argument + " (rendered once into " +
          cache + ")");
      s = prepare_sim_rig(&r.spec, cache);
    }
    if (s.ok()) {
      r.capture = make_rig_capture(r.spec);
      s = r.capture->open();
    }
    TrackerOptions rig_tracker = tracker;
    if (s.ok()) rig_tracker.gaze.zones = r.capture->zones();
    if (s.ok() && own_kernels) {
      r.ncc = kernels.make_session_ncc();
      r.projections = kernels.make_session_projections();
    }
    ProjectionKernel* gaze_kernel = nullptr;
    if (options.run.gaze) gaze_kernel = r.projections ? r.projections.get() : &shared_projections;
    if (s.ok()) s = TrackerProcessor::Create(r.capture->rig(), rig_tracker, gaze_kernel, &r.processor);
    std::optional<AnalyticsSetup> analytics;
    if (options.run.gaze) analytics = AnalyticsSetup{AnalyticsOptions{}, options.run.tasks};
    if (s.ok()) s = r.output.open(r.report->out_dir, analytics, r.capture->rig().fps);
    if (!s.ok()) {
      r.failure = Status::Error("rig " + r.spec.name + ": " + s.message());
      r.state = "failed";
      log(r.failure.message());
      publish_status(r, make_status(r, 0, true));
      continue;
    }
    r.running = true;
  }

  const auto t0 = Clock::now();
  SessionGraphOptions go = graph_options(options.run, static_cast<int>(rigs.size()));
  go.in_flight = std::max(1, options.run.in_flight);
  go.max_concurrent_sessions = 0;  // every rig at once
  SessionGraph graph(*kernels.ncc, go);
  for (auto& rp : rigs) {
    LiveRig* r = rp.get();
    if (!r->running) continue;
    LiveRig& rr = *r;
    rr.output.set_row_listener([r](const PoseRow& row, bool processed) {
      if (!r->mqtt) return;
      std::optional<double> capture_ms, latency_ms;
      if (processed && r->current_capture) {
        const double age = std::chrono::duration<double, std::milli>(Clock::now() - *r->current_capture).count();
        capture_ms = unix_ms_now() - age;
        latency_ms = age;
      }
      (void)r->mqtt->publish(r->topic_pose, pose_json(r->spec.name, row, processed, capture_ms, latency_ms),
                             0, false);
    });
    if (SessionAnalytics* a = rr.output.analytics()) {
      // Completed events and onsets (end_frame -1) on the same topic: a live user gets the
      // alarm when its threshold is crossed, and an unresponsive driver's escalations.
      auto publish = [r](const Event& e) {
        if (r->mqtt) (void)r->mqtt->publish(r->topic_event, event_json(r->spec.name, e), 1, false);
      };
      a->set_event_listener(publish);
      a->set_onset_listener(publish);
    }
    SessionSpec spec;
    spec.feed = &rr.feed;
    spec.processor = rr.processor.get();
    spec.kernel = rr.ncc.get();
    spec.on_start = [r] { r->started = Clock::now(); };
    spec.on_result = [r](const FrameResult& res) {
      {
        std::lock_guard<std::mutex> lock(r->times_mutex);
        while (!r->captured_at.empty() && r->captured_at.front().first < res.frame)
          r->captured_at.pop_front();  // dropped before tracking
        r->current_capture.reset();
        if (!r->captured_at.empty() && r->captured_at.front().first == res.frame) {
          r->current_capture = r->captured_at.front().second;
          r->captured_at.pop_front();
        }
      }
      const Status s = r->output.write(res);  // rows (and their MQTT messages) go out here
      if (r->current_capture)
        r->latency.add(std::chrono::duration<double, std::milli>(Clock::now() - *r->current_capture).count());
      r->last_frame = res.frame;
      r->tracker_state = static_cast<int>(res.state);
      ++r->processed;
      return s;
    };
    spec.on_end = [r](const Status& s) {
      r->ended = Clock::now();
      r->end_status = s;
      r->session_ended = true;
    };
    graph.add_session(std::move(spec));
  }

  // Captures start just before the graph, so that no frame waits for the graph's start.
  for (auto& rp : rigs) {
    LiveRig* r = rp.get();
    if (!r->running) continue;
    r->capture->start(
        [r, t0](StereoFrame&& f, Clock::time_point at) {
          {
            std::lock_guard<std::mutex> lock(r->times_mutex);
            r->captured_at.emplace_back(f.index, at);
          }
          r->last_capture_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(at - t0).count();
          ++r->captured;
          r->feed.push(std::move(f));
        },
        [r](const Status& s) {
          r->capture_ended = true;
          r->feed.close(s);
        });
    r->status_at = Clock::now();
  }
  Status graph_status;
  std::atomic<bool> graph_done{false};
  std::thread graph_thread([&] {
    graph_status = graph.run();
    graph_done = true;
  });

  // Supervisor: states, periodic status, the stop.
  bool stop_sent = false;
  auto last_periodic = Clock::now();
  while (!graph_done) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const bool time_up = options.duration_s > 0 && seconds_since(t0) >= options.duration_s;
    if (!stop_sent && (time_up || interrupt_signal() != 0)) {
      stop_sent = true;
      log(time_up ? "stopping: --duration reached" : "stopping: " +
                                                         std::string(interrupt_signal_name(interrupt_signal())));
      for (auto& r : rigs)
        if (r->running) r->capture->stop();  // ends each feed: the graph drains and returns
    }
    const bool periodic = seconds_since(last_periodic) >= options.status_every_s;
    for (auto& rp : rigs) {
      LiveRig& r = *rp;
      if (!r.running) continue;
      std::string state = r.state;
      const int64_t last_ns = r.last_capture_ns.load();
      const double since_frame =
          last_ns < 0 ? seconds_since(t0) : seconds_since(t0 + std::chrono::nanoseconds(last_ns));
      if (r.session_ended) state = r.end_status.ok() ? "ended" : "failed";
      else if (r.capture_ended) state = "ended";
      else if (since_frame > options.stall_after_s) state = "stalled";
      else if (last_ns >= 0) state = "running";
      const bool changed = state != r.state;
      if (changed) {
        if (state == "stalled") ++r.stalls;
        log("rig " + r.spec.name + ": " + state +
            (state == "stalled" ? " (no frame for " + std::to_string(options.stall_after_s).substr(0, 4) + " s)" : "") +
            (state == "failed" ? ": " + r.end_status.message() : ""));
        r.state = state;
      }
      if (changed || periodic) {
        const double period = seconds_since(r.status_at);
        const RigStatus s = make_status(r, period, periodic || changed);
        r.status_at = Clock::now();
        publish_status(r, s);
      }
    }
    if (periodic) {
      last_periodic = Clock::now();
      std::string line;
      for (auto& r : rigs) {
        const RigStatus& s = r->last_status;
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s%s %s %.1f fps, %lld dropped, p99 %.0f ms", line.empty() ? "" : " | ",
                      s.rig.c_str(), s.state.c_str(), s.fps, static_cast<long long>(s.dropped), s.latency.p99_ms);
        line += buf;
      }
      log(line);
    }
  }
  graph_thread.join();
  for (auto& r : rigs)
    if (r->running) r->capture->stop();

  // Summaries, live.json, the final status, then the broker gets what it is still owed.
  for (auto& rp : rigs) {
    LiveRig& r = *rp;
    LiveRigReport& rep = *r.report;
    if (!r.running) {
      rep.exit_code = 1;
      rep.message = r.failure.message();
      rep.status = r.last_status;
      continue;
    }
    const Status released = r.processor->tracker().release(r.ncc ? *r.ncc : *kernels.ncc);
    const Status finished = r.output.finish();
    RunSummary sum;
    sum.session = r.spec.argument;
    fill_tracking_summary(r.processor->tracker().stats(), r.output, options.run, kernels, &sum);
    sum.wall_s = std::chrono::duration<double>(r.ended - r.started).count();
    sum.fps = sum.wall_s > 0 ? sum.frames / sum.wall_s : 0;
    Status end = r.end_status;
    for (const Status* s : std::initializer_list<const Status*>{&graph_status, &released, &finished})
      if (end.ok() && !s->ok()) end = *s;
    if (!end.ok()) sum.error = end.message();
    r.end_status = end;
    r.state = end.ok() ? "ended" : "failed";
    const Status committed = r.output.commit(sum);
    publish_status(r, make_status(r, seconds_since(r.status_at), true));
    if (!end.ok()) {
      rep.exit_code = 1;
      rep.message = "rig " + r.spec.name + ": " + end.message();
    } else if (!committed.ok()) {
      rep.exit_code = 1;
      rep.message = "rig " + r.spec.name + ": " + committed.message();
    }
  }
  // The broker gets what it is still owed (a restarting one has time to come back), then
  // live.json records the final figures, MQTT's included.
  for (auto& r : rigs) {
    if (!r->mqtt || r->mqtt->flush(kFlushTimeoutS)) continue;
    const MqttStats m = r->mqtt->stats();
    log("rig " + r->spec.name + ": " + std::to_string(m.queued) +
        " event/status messages not delivered (" + r->mqtt->last_error() +
        "); events.csv has every event");
  }
  for (auto& rp : rigs) {
    LiveRig& r = *rp;
    if (!r.running) continue;
    RigStatus final_status = r.last_status;
    if (r.mqtt) {
      const MqttStats m = r.mqtt->stats();
      final_status.mqtt_dropped = m.dropped_offline;
      final_status.mqtt_denied = m.denied;
      final_status.mqtt_queued = m.queued;
    }
    r.report->status = final_status;
    if (Status s = write_live_json(r.report->out_dir + "/" + output_files::kLive, final_status);
        !s.ok() && r.report->exit_code == 0) {
      r.report->exit_code = 1;
      r.report->message = "rig " + r.spec.name + ": " + s.message();
    }
  }
  return graph_status;
}

}  // namespace gazeflow
