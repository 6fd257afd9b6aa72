// Rig arguments of `gazeflow live`: sim:// URIs, session directories, rig files.
#include "host/live/rig_spec.h"

#include "host/io/yaml_file.h"

#include <cstdlib>
#include <filesystem>
#include <set>

#include <opencv2/core/persistence.hpp>

#include "host/sim/sim_options.h"

namespace gazeflow {
namespace fs = std::filesystem;
namespace {

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() > 64) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

Status bad(const std::string& arg, const std::string& why) {
  return Status::Error("rig '" + arg + "': " + why);
}

bool to_double(const std::string& v, double* out) {
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !std::isfinite(d)) return false;
  *out = d;
  return true;
}

// The query parameters every replayed rig takes (sim:// and session directories).
Status replay_param(const std::string& arg, const std::string& key, const std::string& value,
                    RigSpec* r, bool* used) {
  *used = true;
  double d = 0;
  if (key == "name") {
    r->name = value;
  } else if (key == "repeat") {
    if (!to_double(value, &d) || d < 0 || d != std::floor(d) || d > 1e6)
      return bad(arg, "repeat must be a whole number >= 0 (got '" + value + "')");
    r->repeat = static_cast<int>(d);
  } else if (key == "stall_at") {
    if (!to_double(value, &d) || d < 0) return bad(arg, "stall_at must be seconds >= 0");
    r->stall_at_s = d;
  } else if (key == "stall_for") {
    if (!to_double(value, &d) || d <= 0) return bad(arg, "stall_for must be seconds > 0");
    r->stall_for_s = d;
  } else if (key == "fps") {
    if (!to_double(value, &d) || d <= 0 || d > 1000) return bad(arg, "fps must be in (0, 1000]");
    r->fps = d;
  } else if (key == "late") {
    if (value != "skip" && value != "wait")
      return bad(arg, "late must be skip or wait (got '" + value + "')");
    r->wait_when_late = value == "wait";
  } else if (key == "credentials") {
    r->credentials = value;
  } else {
    *used = false;
  }
  return Status::Ok();
}

Status parse_query(const std::string& arg, const std::string& query, RigSpec* r) {
  size_t pos = 0;
  while (pos < query.size()) {
    size_t amp = query.find('&', pos);
    if (amp == std::string::npos) amp = query.size();
    const std::string item = query.substr(pos, amp - pos);
    pos = amp + 1;
    if (item.empty()) continue;
    const size_t eq = item.find('=');
    if (eq == std::string::npos) return bad(arg, "parameter '" + item + "' has no value");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    bool used = false;
    if (Status s = replay_param(arg, key, value, r, &used); !s.ok()) return s;
    if (used) continue;
    double d = 0;
    if (r->kind == RigSpec::Kind::kSim && key == "seed") {
      if (!to_double(value, &d) || d < 0 || d != std::floor(d) || d > 4294967295.0)
        return bad(arg, "seed must be a whole number >= 0 (got '" + value + "')");
      r->seed = static_cast<int>(static_cast<uint32_t>(d));
    } else if (r->kind == RigSpec::Kind::kSim && key == "seconds") {
      if (!to_double(value, &d) || d <= 0 || d > 600)
        return bad(arg, "seconds must be in (0, 600] (got '" + value + "')");
      r->seconds = d;
    } else {
      return bad(arg, "unknown parameter '" + key + "'");
    }
  }
  if ((r->stall_at_s >= 0) != (r->stall_for_s > 0))
    return bad(arg, "stall_at and stall_for go together");
  return Status::Ok();
}

Status read_rig_file(const std::string& path, RigSpec* r) {
  cv::FileStorage fs;
  // The shared reader: paths with a newline work, a missing file says so (docs/guarantees.md).
  if (Status s = open_yaml(path, &fs); !s.ok()) return s;
  const fs::path dir = fs::path(path).parent_path();
  auto text = [&](const char* key, std::string* out, bool required) -> Status {
    const cv::FileNode n = fs[key];
    if (n.empty()) return required ? Status::Error(path + ": '" + key + "' is missing") : Status::Ok();
    if (n.isInt()) *out = std::to_string(static_cast<int>(n));
    else if (n.isString()) *out = static_cast<std::string>(n);
    else return Status::Error(path + ": '" + key + "' must be a string or a device number");
    return Status::Ok();
  };
  for (auto [key, out, req] : {std::tuple{"right", &r->right, true}, {"left", &r->left, true},
                               {"calibration", &r->calibration, true},
                               {"name", &r->name, false}, {"credentials", &r->credentials, false}})
    if (Status s = text(key, out, req); !s.ok()) return s;
  // Relative files are relative to the rig file; device numbers and pipelines stay as they are.
  auto resolve = [&](std::string* p) {
    if (!p->empty() && fs::path(*p).is_relative() && fs::exists(dir / *p)) *p = (dir / *p).string();
  };
  resolve(&r->calibration);
  resolve(&r->right);
  resolve(&r->left);
  resolve(&r->credentials);
  const cv::FileNode tol = fs["pair_tolerance_ms"];
  if (!tol.empty()) {
    if (!tol.isReal() && !tol.isInt()) return Status::Error(path + ": 'pair_tolerance_ms' must be a number");
    r->pair_tolerance_ms = static_cast<double>(tol);
    if (!(r->pair_tolerance_ms > 0)) return Status::Error(path + ": 'pair_tolerance_ms' must be > 0");
  }
  return Status::Ok();
}

}  // namespace

Status parse_rig_spec(const std::string& argument, int position, RigSpec* out) {
  RigSpec r;
  r.argument = argument;
  r.name = "rig" + std::to_string(position);
  const std::string sim = "sim://";
  if (argument.rfind(sim, 0) == 0) {
    r.kind = RigSpec::Kind::kSim;
    const std::string rest = argument.substr(sim.size());
    const size_t q = rest.find('?');
    r.scenario = rest.substr(0, q);
    bool known = false;
    for (const auto& n : sim_scenario_names()) known |= n == r.scenario;
    if (!known) {
      std::string names;
      for (const auto& n : sim_scenario_names()) names += (names.empty() ? "" : ", ") + n;
      return bad(argument, "unknown scenario '" + r.scenario + "' (one of " + names + ")");
    }
    if (q != std::string::npos)
      if (Status s = parse_query(argument, rest.substr(q + 1), &r); !s.ok()) return s;
  } else {
    std::string path = argument, query;
    if (const size_t q = argument.find('?'); q != std::string::npos) {
      path = argument.substr(0, q);
      query = argument.substr(q + 1);
    }
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
      r.kind = RigSpec::Kind::kReplay;
      r.session_dir = path;
      const std::string stem = fs::path(path).lexically_normal().filename().string();
      if (valid_name(stem)) r.name = stem;
      if (Status s = parse_query(argument, query, &r); !s.ok()) return s;
    } else if (fs::is_regular_file(path, ec)) {
      if (!query.empty()) return bad(argument, "a rig file takes no parameters");
      r.kind = RigSpec::Kind::kCameras;
      const std::string stem = fs::path(path).stem().string();
      if (valid_name(stem)) r.name = stem;
      if (Status s = read_rig_file(path, &r); !s.ok()) return s;
    } else {
      return bad(argument, "neither sim://SCENARIO, a session directory nor a rig file");
    }
  }
  if (!valid_name(r.name))
    return bad(argument, "name '" + r.name + "' must be 1-64 of A-Z a-z 0-9 _ -");
  *out = std::move(r);
  return Status::Ok();
}

Status check_rig_names(const std::vector<RigSpec>& rigs) {
  std::set<std::string> seen;
  for (const auto& r : rigs)
    if (!seen.insert(r.name).second)
      return Status::Error("two rigs are named '" + r.name + "' (give one ?name=... or name:)");
  return Status::Ok();
}

}  // namespace gazeflow
