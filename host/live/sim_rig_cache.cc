// Render-once cache of simulated live rigs.
#include "host/live/sim_rig_cache.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "host/sim/simulator.h"

namespace gazeflow {
namespace fs = std::filesystem;

std::string default_sim_cache() {
  if (const char* e = std::getenv("GAZEFLOW_SIM_CACHE"); e && *e) return e;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/gazeflow/sim";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/gazeflow/sim";
  return "/tmp/gazeflow-sim-cache";
}

Status prepare_sim_rig(RigSpec* spec, const std::string& cache_dir,
                       const std::function<void(int, int)>& progress) {
  SimOptions o;
  o.scenario = spec->scenario;
  o.seed = static_cast<uint32_t>(spec->seed);
  o.seconds = spec->seconds;
  if (Status s = o.Check(); !s.ok()) return Status::Error("rig '" + spec->argument + "': " + s.message());
  char key[160];
  std::snprintf(key, sizeof key, "%s-seed%u-%gs", o.scenario.c_str(), o.seed, o.seconds);
  const fs::path dir = fs::path(cache_dir) / key;
  spec->session_dir = dir.string();
  std::error_code ec;
  if (fs::exists(dir / "truth.csv", ec) && fs::exists(dir / "rig.yml", ec)) return Status::Ok();
  fs::create_directories(cache_dir, ec);
  if (ec) return Status::Error(cache_dir + ": cannot create the simulation cache: " + ec.message());
  const fs::path tmp = fs::path(cache_dir) / (std::string(key) + ".tmp." + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  if (Status s = render_session(o, tmp.string(), progress); !s.ok()) {
    fs::remove_all(tmp, ec);
    return s;
  }
  fs::rename(tmp, dir, ec);
  if (ec && !fs::exists(dir / "truth.csv")) {  // another process may have renamed its copy first
    fs::remove_all(tmp, ec);
    return Status::Error(dir.string() + ": cannot store the rendered rig: " + ec.message());
  }
  fs::remove_all(tmp, ec);
  return Status::Ok();
}

}  // namespace gazeflow
