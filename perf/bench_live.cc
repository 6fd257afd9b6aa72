// gazeflow live under load (docs/live.md "Real-time policy"): N replayed rigs at F fps through a
// real Mosquitto broker on a loopback port, for each N and F asked. Measures per rig the frames
// tracked per second and dropped, and the latency from capture to the subscriber's receipt of the
// pose message (p50 / p99, over the whole run and after a 2 s warm-up), and checks that no result
// and no event is lost between poses.csv / events.csv and the broker. The frames are pre-rendered
// (the simulator's render cost is measured and stated apart).
// Prints progress on stderr and the JSON result on stdout; writes it to --out FILE only.
#include <mosquitto.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "host/io/atomic_file.h"
#include "host/live/live_json.h"
#include "host/live/rig_spec.h"
#include "host/live/sim_rig_cache.h"
#include "host/sim/simulator.h"
// The tests' broker helper: a real mosquitto with its own config on a free loopback port.
#include "tests/host/live/mosquitto_broker.h"

namespace gazeflow {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Receipt times of every pose and event message, per rig.
struct Collector {
  std::mutex m;
  std::map<std::string, std::vector<std::pair<json, double>>> poses;  // message, receipt ms
  std::map<std::string, int> events;
};

struct Subscription {
  mosquitto* mosq = nullptr;
  bool subscribed = false;
};

void on_message(mosquitto*, void* obj, const mosquitto_message* msg) {
  const double now = unix_ms_now();
  auto* c = static_cast<Collector*>(obj);
  const std::string topic = msg->topic;
  const std::string payload(static_cast<const char*>(msg->payload), msg->payloadlen);
  const size_t a = topic.find('/'), b = topic.rfind('/');
  if (a == std::string::npos || b == a) return;
  const std::string rig = topic.substr(a + 1, b - a - 1), kind = topic.substr(b + 1);
  std::lock_guard<std::mutex> lock(c->m);
  if (kind == "pose") c->poses[rig].emplace_back(json::parse(payload), now);
  else if (kind == "event") ++c->events[rig];
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = static_cast<size_t>(std::ceil(p * v.size()));
  return v[std::min(v.size() - 1, i == 0 ? 0 : i - 1)];
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_rows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  int n = -1;  // the header
  while (std::getline(in, line)) ++n;
  return std::max(0, n);
}

json run_case(const std::string& gazeflow, const std::string& session, int rigs, double fps,
              double seconds, const fs::path& work) {
  testing::MosquittoBroker broker(std::vector<std::pair<std::string, std::string>>{{"bench", "bench"}});
  if (Status s = broker.start(); !s.ok()) return {{"error", s.message()}};
  std::ofstream(broker.dir() + "/cred") << "bench:bench\n";
  Collector c;
  mosquitto* sub = mosquitto_new(nullptr, true, &c);
  mosquitto_username_pw_set(sub, "bench", "bench");
  mosquitto_message_callback_set(sub, &on_message);
  mosquitto_connect_callback_set(sub, [](mosquitto* m, void*, int rc) {
    if (rc == 0) mosquitto_subscribe(m, nullptr, "gazeflow/#", 1);
  });
  mosquitto_connect_async(sub, "127.0.0.1", broker.port(), 10);
  mosquitto_loop_start(sub);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  const fs::path out = work / ("r" + std::to_string(rigs) + "_f" + std::to_string(int(fps)));
  fs::remove_all(out);
  std::string cmd = "'" + gazeflow + "' live";
  for (int i = 0; i < rigs; ++i)
    cmd += " '" + session + "?name=r" + std::to_string(i + 1) + "&fps=" + std::to_string(fps) + "'";
  char dur[32];
  std::snprintf(dur, sizeof dur, "%g", seconds);
  cmd += " -o '" + out.string() + "' --duration " + dur + " --mqtt mqtt://127.0.0.1:" +
         std::to_string(broker.port()) + " --mqtt-credentials " + broker.dir() + "/cred --backend cpu" +
         " >'" + out.string() + ".log' 2>&1";
  std::fprintf(stderr, "bench_live: %d rig(s) at %g fps for %g s\n", rigs, fps, seconds);
  const int status = std::system(cmd.c_str());
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the last messages in flight
  mosquitto_disconnect(sub);
  mosquitto_loop_stop(sub, false);
  mosquitto_destroy(sub);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return {{"error", "gazeflow live failed: " + slurp(out.string() + ".log")}};

  json per_rig = json::array();
  std::vector<double> all, steady;
  int64_t captured = 0, processed = 0, dropped = 0, lost_results = 0, lost_events = 0;
  for (int i = 0; i < rigs; ++i) {
    const std::string name = "r" + std::to_string(i + 1);
    const json lj = json::parse(slurp(out / name / "live.json"));
    const int rows = count_rows(out / name / "poses.csv");
    const int event_rows = count_rows(out / name / "events.csv");
    std::set<int> frames;
    std::vector<double> lat;
    for (const auto& [m, at] : c.poses[name]) {
      frames.insert(m["frame"].get<int>());
      if (!m.contains("capture_ms")) continue;
      const double l = at - m["capture_ms"].get<double>();
      lat.push_back(l);
      all.push_back(l);
      if (m["time_s"].get<double>() >= 2.0) steady.push_back(l);
    }
    const int lost = rows - static_cast<int>(frames.size());
    const int lost_ev = event_rows - c.events[name];
    captured += lj["captured"].get<int64_t>();
    processed += lj["processed"].get<int64_t>();
    dropped += lj["dropped"].get<int64_t>();
    lost_results += lost;
    lost_events += lost_ev;
    per_rig.push_back({{"rig", name},
                       {"captured", lj["captured"]},
                       {"processed", lj["processed"]},
                       {"dropped", lj["dropped"]},
                       {"tracked_fps", lj["processed"].get<double>() / seconds},
                       {"receipt_latency_p50_ms", percentile(lat, 0.5)},
                       {"receipt_latency_p99_ms", percentile(lat, 0.99)},
                       {"rows", rows},
                       {"lost_results", lost},
                       {"events", event_rows},
                       {"lost_events", lost_ev}});
  }
  const double drop_rate = captured > 0 ? double(dropped) / captured : 0;
  return {{"rigs", rigs},
          {"fps", fps},
          {"seconds", seconds},
          {"tracked_fps_per_rig", double(processed) / rigs / seconds},
          {"drop_rate", drop_rate},
          {"sustained", drop_rate < 0.01},
          {"receipt_latency_p50_ms", percentile(all, 0.5)},
          {"receipt_latency_p99_ms", percentile(all, 0.99)},
          {"steady_latency_p50_ms", percentile(steady, 0.5)},
          {"steady_latency_p99_ms", percentile(steady, 0.99)},
          {"lost_results", lost_results},
          {"lost_events", lost_events},
          {"per_rig", per_rig}};
}

int main_impl(int argc, char** argv) {
  CLI::App app("gazeflow live under load: N replayed rigs through a real broker (docs/live.md)",
               "bench_live");
  std::vector<int> rig_counts{1, 2, 4};
  std::vector<double> rates{30, 15};
  double seconds = 20;
  std::string gazeflow = GAZEFLOW_BINARY_DIR "/gazeflow", session, out;
  app.add_option("--rigs", rig_counts, "rig counts to run (default 1 2 4)")->delimiter(',');
  app.add_option("--fps", rates, "frame rates to replay at (default 30 15)")->delimiter(',');
  app.add_option("--seconds", seconds, "length of each run (default 20)");
  app.add_option("--gazeflow", gazeflow, "the gazeflow binary (default: this build's)");
  app.add_option("--session", session, "session to replay (default: sim driving, 4.5 s, rendered once)");
  app.add_option("--out", out, "also write the JSON there (atomically)");
  CLI11_PARSE(app, argc, argv);

  mosquitto_lib_init();
  json result;
  // The simulator's own cost, apart: the rigs replay pre-rendered frames.
  {
    SimOptions o;
    o.scenario = "driving";
    o.seconds = 2;
    std::unique_ptr<Simulator> sim;
    if (Status s = Simulator::Create(o, &sim); !s.ok()) {
      std::fprintf(stderr, "bench_live: %s\n", s.message().c_str());
      return 1;
    }
    cv::Mat l, r;
    TruthRow t;
    sim->render(0, &l, &r, &t);
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 1; f <= 10; ++f) sim->render(f, &l, &r, &t);
    result["sim_render_ms_per_stereo_frame"] =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / 10;
  }
  if (session.empty()) {
    RigSpec spec;
    if (Status s = parse_rig_spec("sim://driving?seconds=4.5&seed=10", 1, &spec); !s.ok()) return 1;
    if (Status s = prepare_sim_rig(&spec, default_sim_cache()); !s.ok()) {
      std::fprintf(stderr, "bench_live: %s\n", s.message().c_str());
      return 1;
    }
    session = spec.session_dir;
  }
  const fs::path work = fs::temp_directory_path() / ("gazeflow_bench_live_" + std::to_string(::getpid()));
  fs::create_directories(work);
  result["session"] = session;
  result["machine_cores"] = std::thread::hardware_concurrency();
  result["cases"] = json::array();
  for (double fps : rates)
    for (int n : rig_counts) {
      json c = run_case(gazeflow, session, n, fps, seconds, work);
      std::fprintf(stderr, "  %s\n", c.dump().substr(0, 400).c_str());
      result["cases"].push_back(std::move(c));
    }
  // The highest rig count sustained (< 1 % dropped) at each rate.
  for (double fps : rates) {
    int best = 0;
    for (const auto& c : result["cases"])
      if (c.value("fps", 0.0) == fps && c.value("sustained", false)) best = std::max(best, c["rigs"].get<int>());
    result["max_sustained_rigs"][std::to_string(int(fps)) + "fps"] = best;
  }
  fs::remove_all(work);
  const std::string text = result.dump(2) + "\n";
  std::fputs(text.c_str(), stdout);
  if (!out.empty())
    if (Status s = write_file_atomic(out, text); !s.ok()) {
      std::fprintf(stderr, "bench_live: %s\n", s.message().c_str());
      return 1;
    }
  return 0;
}

}  // namespace
}  // namespace gazeflow

int main(int argc, char** argv) { return gazeflow::main_impl(argc, argv); }
