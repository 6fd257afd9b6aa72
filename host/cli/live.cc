// `gazeflow live RIG...`: N live rigs in one process -> OUT/<rig>/poses.csv, events.csv,
// summary.json, live.json and, with --mqtt, the gazeflow/<rig>/{pose,event,status} topics
// (docs/live.md). Parsed with CLI11.
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "host/cli/command.h"
#include "host/io/path_safety.h"
#include "host/live/live_runner.h"
#include "host/run/interrupt.h"
#include "host/run/session_runner.h"

namespace gazeflow::cli {
namespace {

const char* const kDescription =
    "Tracks several live stereo rigs at once, in real time: a rig that tracking cannot keep\n"
    "up with has its oldest frames dropped (counted), never its results. Each rig writes\n"
    "OUT/<rig>/poses.csv and events.csv row by row, and summary.json and live.json (its final\n"
    "status: frames captured, processed, dropped, latency) at the end. With --mqtt, each rig\n"
    "also publishes to a broker (docs/live.md):\n"
    "  <root>/<rig>/pose    every poses.csv row as JSON (QoS --pose-qos)\n"
    "  <root>/<rig>/event   each events.csv row as JSON (QoS 1, queued while the broker is away)\n"
    "  <root>/<rig>/status  state, fps, drops, latency (retained; last will: offline)\n"
    "\n"
    "RIG is one of:\n"
    "  sim://SCENARIO[?seed=N&seconds=S]  the simulator (gazeflow synth's scenarios), rendered\n"
    "                         once into --sim-cache and replayed in real time\n"
    "  SESSION_DIR            a recorded session, replayed at its rig.yml frame rate\n"
    "  RIG.yml                two cameras: right:, left: (a V4L2 device number, a video file, a\n"
    "                         GStreamer pipeline or a stream URL), calibration: (rig.yml),\n"
    "                         optional name:, pair_tolerance_ms: (default 10), credentials:\n"
    "Replayed rigs take ?name=NAME, ?repeat=N (passes, forwards then backwards; default: until\n"
    "stopped), ?fps=F (played at F frames/s: load tests) and, for fault drills,\n"
    "?stall_at=S&stall_for=S (no frames for a while).\n";

const char* const kFooter =
    "\nRuns until --duration, SIGINT / SIGTERM, or the end of every rig's recording.\n"
    "\n"
    "exit codes:\n"
    "  0  every rig ran and its outputs are complete (also when stopped by a signal)\n"
    "  1  a rig failed (camera never opened, stream or write error: one line per rig names\n"
    "     it; the other rigs ran to the end), or, before anything ran, the broker refused a\n"
    "     rig's login or denied it its status topic (the ACL: a login unlike the rig's name)\n"
    "  2  usage error\n";

int run_live_command(int argc, char** argv) {
  CLI::App app(kDescription, "gazeflow live");
  app.footer(kFooter);
  app.get_formatter()->column_width(30);
  std::vector<std::string> rig_args;
  LiveOptions o;
  app.add_option("RIG", rig_args, "rigs to track (see above)")->required();
  app.add_option("-o,--out", o.out_dir, "output directory, one folder per rig (required)")
      ->required();
  app.add_option("--mqtt", o.mqtt_url, "broker: mqtt://HOST[:PORT] or mqtts://HOST[:PORT] (TLS)");
  app.add_option("--mqtt-credentials", o.credentials,
                 "file whose first line is user:password; {rig} in the name stands for the "
                 "rig's name (one user per rig, see docs/examples/mosquitto.acl)");
  app.add_option("--mqtt-ca", o.ca_file, "CA certificate (PEM) that signed the broker's, for mqtts://");
  app.add_option("--topic-root", o.topic_root, "topic prefix (default gazeflow)");
  app.add_option("--pose-qos", o.pose_qos, "QoS of the pose messages: 0 (default) or 1");
  app.add_option("--duration", o.duration_s, "stop after S seconds (default: run until stopped)");
  app.add_option("--stall-after", o.stall_after_s,
                 "a rig with no frame for S seconds is reported stalled (default 1)");
  app.add_option("--status-every", o.status_every_s, "status period in seconds (default 1)");
  app.add_option("--queue", o.queue, "captured frames waiting per rig; older ones are dropped (default 1)");
  app.add_option("--sim-cache", o.sim_cache,
                 "where sim:// rigs are rendered (default $GAZEFLOW_SIM_CACHE or ~/.cache/gazeflow/sim)");
  app.add_option("--http", o.http_port,
                 "serve the instructor page on this port (0: any free port; the URL is logged)");
  app.add_option("--http-bind", o.http_bind, "address the page listens on (default 127.0.0.1)");
  app.add_option("--broker-ws", o.broker_ws,
                 "the broker's WebSocket URL the page connects to (default ws://<--mqtt host>:9001)");
  // The tracking options of gazeflow run, validated by the same code.
  std::map<std::string, std::string> run_values;
  const std::vector<std::pair<std::string, std::string>> run_opts{
      {"backend", "NCC kernel backend: auto (default), vulkan or cpu"},
      {"pose", "pose solver inside RANSAC: lm (default) or posit"},
      {"seed", "RANSAC / model-fit random seed (default 1)"},
      {"in-flight", "frames of one rig between its feed and its result (default 1)"},
      {"reregister", "texture re-registering: mixed (default) or step"},
      {"extension", "model extension: on (default) or off"},
      {"ba", "bundle adjustment off the frame path: on (default) or off"},
      {"gaze", "eyes, gaze, zones and distraction events: on (default) or off"},
      {"tasks", "task timeline CSV for the per-task statistics"}};
  std::map<std::string, CLI::Option*> run_handles;
  for (const auto& [name, help] : run_opts)
    run_handles[name] = app.add_option("--" + name, run_values[name], help);
  bool progress = false;
  app.add_flag("--progress", progress,
               "print every rig's status line each --status-every seconds, not only state changes");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "gazeflow live: %s (see --help)\n", e.what());
    return kExitUsage;
  }
  if (Status s = parse_run_options(
          [&](const std::string& k) -> std::optional<std::string> {
            auto h = run_handles.find(k);
            if (h == run_handles.end() || h->second->count() == 0) return std::nullopt;
            return run_values[k];
          },
          &o.run);
      !s.ok()) {
    std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
    return kExitUsage;
  }
  if (run_handles["in-flight"]->count() == 0) o.run.in_flight = 1;  // live: lowest latency
  if (Status s = o.Check(); !s.ok()) {
    std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
    return kExitUsage;
  }
  std::vector<RigSpec> rigs;
  for (size_t i = 0; i < rig_args.size(); ++i) {
    RigSpec r;
    if (Status s = parse_rig_spec(rig_args[i], static_cast<int>(i) + 1, &r); !s.ok()) {
      std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
      return kExitUsage;
    }
    rigs.push_back(std::move(r));
  }
  if (Status s = check_rig_names(rigs); !s.ok()) {
    std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
    return kExitUsage;
  }
  // OUT apart from every file or folder the rigs read (recorded sessions, video files,
  // calibrations, credentials): OUT/<rig> is written row by row.
  {
    std::vector<std::string> inputs;
    for (const RigSpec& r : rigs) {
      if (r.kind == RigSpec::Kind::kReplay) inputs.push_back(r.session_dir);
      for (const std::string* f : {&r.left, &r.right, &r.calibration, &r.credentials})
        if (!f->empty() && std::filesystem::exists(*f)) inputs.push_back(*f);
    }
    for (const std::string* f : {&o.run.tasks_file, &o.credentials, &o.ca_file})
      if (!f->empty()) inputs.push_back(*f);
    if (Status s = check_output_apart(o.out_dir, "-o", inputs, "the input"); !s.ok()) {
      std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
      return kExitUsage;
    }
  }
  if (Status s = load_run_tasks(&o.run); !s.ok()) {
    std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
    return kExitBadInput;
  }

  KernelSet kernels;
  if (Status s = make_kernel_set(KernelSetOptions::of(o.run.backend), &kernels); !s.ok()) {
    std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  std::fprintf(stderr, "gazeflow: %s\n", kernels.log.c_str());
  o.log = [progress](const std::string& line) {
    // The periodic line has an fps figure; state changes are always shown.
    const bool periodic = line.find(" fps, ") != std::string::npos;
    if (!periodic || progress) std::fprintf(stderr, "gazeflow live: %s\n", line.c_str());
  };
  install_interrupt_handlers();
  std::vector<LiveRigReport> reports;
  if (Status s = run_live(std::move(rigs), o, kernels, &reports); !s.ok()) {
    std::fprintf(stderr, "gazeflow live: %s\n", s.message().c_str());
    return kExitBadInput;
  }
  int code = kExitOk;
  for (const LiveRigReport& r : reports) {
    if (r.exit_code != kExitOk) {
      std::fprintf(stderr, "gazeflow live: %s\n", r.message.c_str());
      code = kExitBadInput;
      continue;
    }
    const RigStatus& s = r.status;
    std::printf("%s: %lld frames captured, %lld tracked, %lld dropped, latency p50 %.1f / p99 %.1f ms -> %s\n",
                r.name.c_str(), static_cast<long long>(s.captured),
                static_cast<long long>(s.processed), static_cast<long long>(s.dropped),
                s.latency_total.p50_ms, s.latency_total.p99_ms, r.out_dir.c_str());
  }
  return code;
}

}  // namespace

GAZEFLOW_COMMAND(live, "live", "track live stereo rigs in real time -> CSV files and MQTT",
                 run_live_command);

}  // namespace gazeflow::cli
