// Parsing and mapping of the run/batch options.
#include "host/run/run_options.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <thread>

#include <fstream>
#include <sstream>

#include "host/io/session_fingerprint.h"
#include "host/io/tasks_csv.h"

namespace gazeflow {

namespace {

bool parse_int(const std::string& s, long lo, long hi, long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (*end || errno == ERANGE || v < lo || v > hi) return false;
  *out = v;
  return true;
}

}  // namespace

Status RunOptions::Check() const {
  if (in_flight < 1) return Status::Error("--in-flight must be at least 1");
  if (max_frames < -1 || max_frames == 0)
    return Status::Error("--max-frames must be a positive number of frames");
  if (jobs < 0) return Status::Error("-j must be a positive number of sessions");
  return Status::Ok();
}

const std::vector<std::string>& run_option_names() {
  static const std::vector<std::string> names{"backend",   "pose",      "max-frames", "seed",
                                              "in-flight", "reregister", "extension", "ba",
                                              "gaze",      "tasks",     "export"};
  return names;
}

const std::vector<std::string>& run_flag_names() {
  static const std::vector<std::string> names{"allow-gaps"};
  return names;
}

Status parse_run_options(const std::function<std::optional<std::string>(const std::string&)>& get,
                         RunOptions* out) {
  RunOptions o;
  if (auto v = get("backend")) {
    auto b = parse_backend(*v);
    if (!b) return Status::Error("--backend must be auto, vulkan or cpu (got '" + *v + "')");
    o.backend = *b;
  }
  if (auto v = get("pose")) {
    if (*v == "lm") o.pose_solver = PoseSolver::kLm;
    else if (*v == "posit") o.pose_solver = PoseSolver::kPosit;
    else return Status::Error("--pose must be lm or posit (got '" + *v + "')");
  }
  long n = 0;
  if (auto v = get("max-frames")) {
    if (!parse_int(*v, 1, 1L << 30, &n))
      return Status::Error("--max-frames must be a positive integer (got '" + *v + "')");
    o.max_frames = static_cast<int>(n);
  }
  if (auto v = get("seed")) {
    if (!parse_int(*v, 0, 4294967295L, &n))
      return Status::Error("--seed must be an integer in [0, 4294967295] (got '" + *v + "')");
    o.seed = static_cast<uint32_t>(n);
  }
  if (auto v = get("in-flight")) {
    if (!parse_int(*v, 1, 1024, &n))
      return Status::Error("--in-flight must be an integer in [1, 1024] (got '" + *v + "')");
    o.in_flight = static_cast<int>(n);
  }
  if (auto v = get("reregister")) {
    if (*v == "mixed") o.reregister = ReregisterPolicy::kMixedView;
    else if (*v == "step") o.reregister = ReregisterPolicy::kViewChange;
    else return Status::Error("--reregister must be mixed or step (got '" + *v + "')");
  }
  for (const auto& [name, flag] : {std::pair<const char*, bool*>{"extension", &o.extension},
                                   {"ba", &o.bundle_adjustment},
                                   {"gaze", &o.gaze}}) {
    if (auto v = get(name)) {
      if (*v != "on" && *v != "off")
        return Status::Error(std::string("--") + name + " must be on or off (got '" + *v + "')");
      *flag = *v == "on";
    }
  }
  if (auto v = get("tasks")) {
    if (v->empty()) return Status::Error("--tasks needs a file name");
    o.tasks_file = *v;
  }
  o.allow_gaps = get("allow-gaps").has_value();
  if (auto v = get("export")) {
    if (*v != "openface") return Status::Error("--export must be openface (got '" + *v + "')");
    o.export_openface = true;
  }
  if (auto v = get("j")) {
    if (!parse_int(*v, 1, 4096, &n))
      return Status::Error("-j must be a positive integer (got '" + *v + "')");
    o.jobs = static_cast<int>(n);
  }
  *out = o;
  return Status::Ok();
}

Status load_run_tasks(RunOptions* o) {
  o->tasks.clear();
  o->tasks_hash.clear();
  if (o->tasks_file.empty()) return Status::Ok();
  if (Status s = read_tasks_csv(o->tasks_file, &o->tasks); !s.ok()) return s;
  std::ifstream in(o->tasks_file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  o->tasks_hash = content_hash_hex(bytes.str());
  return Status::Ok();
}

const char* pose_solver_name(PoseSolver s) { return s == PoseSolver::kPosit ? "posit" : "lm"; }

TrackerOptions tracker_options(const RunOptions& o) {
  TrackerOptions t;
  // A machine without opencv-data (the GPU bundle, perf/gpu/) names where the cascades are.
  if (const char* dir = std::getenv("GAZEFLOW_CASCADE_DIR"); dir && *dir) {
    t.face_cascade = std::string(dir) + "/haarcascade_frontalface_default.xml";
    t.gaze.eye_cascade = std::string(dir) + "/haarcascade_eye.xml";
  }
  t.seed = o.seed;
  t.pose.camera.solver = o.pose_solver;
  t.reregister.policy = o.reregister;
  t.extension.enabled = o.extension;
  t.ba.enabled = o.bundle_adjustment;
  t.gaze.enabled = o.gaze;
  return t;
}

SessionGraphOptions graph_options(const RunOptions& o, int sessions) {
  SessionGraphOptions g;
  g.in_flight = o.in_flight;
  // Default: every session at once up to twice the cores (each session's chain is serial,
  // so more sessions than cores still overlap decoding with tracking), bounded for memory.
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  g.max_concurrent_sessions = o.jobs > 0 ? o.jobs : std::min(sessions, std::max(4, 2 * hw));
  return g;
}

}  // namespace gazeflow
