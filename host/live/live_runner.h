// Runs N live rigs in one session graph (gazeflow live, docs/live.md): each rig's capture
// thread pushes frames into its FrameFeed, tracking takes the newest, results go row by row
// to OUT/<rig>/poses.csv and events.csv and, with a broker, to MQTT; a status per rig
// (state, fps, drops, latency) is published retained and written to OUT/<rig>/live.json.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "base/status.h"
#include "host/live/live_json.h"
#include "host/live/rig_spec.h"
#include "host/run/run_options.h"
#include "kernels/kernel_set.h"

namespace gazeflow {

struct LiveOptions {
  RunOptions run;        // backend, pose solver, gaze stage, ... as for gazeflow run
  std::string out_dir;   // OUT: one folder per rig
  // MQTT ("" = no broker): mqtt[s]://HOST[:PORT], a credentials file ("{rig}" in it stands
  // for the rig's name), a CA file for TLS, the topic root and the pose messages' QoS.
  std::string mqtt_url, credentials, ca_file;
  std::string topic_root = "gazeflow";
  int pose_qos = 0;
  double duration_s = 0;       // stop after this long (0: at SIGINT / SIGTERM or the end)
  double stall_after_s = 1.0;  // a rig with no frame for this long is stalled
  double status_every_s = 1.0;
  int queue = 1;               // frames waiting per rig; older ones are dropped
  std::string sim_cache;       // where sim:// rigs are rendered ("" = default_sim_cache())
  // The instructor page (--http PORT; -1: none, 0: any free port), the address it listens on,
  // and the broker's WebSocket URL the page connects to ("" = ws://<broker host>:9001).
  int http_port = -1;
  std::string http_bind = "127.0.0.1";
  std::string broker_ws;
  std::function<void(const std::string&)> log;  // state changes and progress lines

  Status Check() const;
};

struct LiveRigReport {
  std::string name, argument, out_dir;
  int exit_code = 0;     // 0, or 1 when the rig failed (camera, read or write error)
  std::string message;   // one line when exit_code != 0
  RigStatus status;      // the final status
};

// Opens every rig (one that cannot be opened is reported failed, the others run), runs them
// until the duration, a signal, or every rig's end, then writes each rig's summary.json and
// live.json. An error only when nothing could run at all (bad options, graph failure).
Status run_live(std::vector<RigSpec> rigs, const LiveOptions& options, KernelSet& kernels,
                std::vector<LiveRigReport>* reports);

}  // namespace gazeflow
