// MQTT payloads of gazeflow live, written with nlohmann-json from the CSV rows themselves, so
// the messages carry exactly the columns of poses.csv and events.csv.
#include "host/live/live_json.h"

#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "host/io/csv.h"

namespace gazeflow {
namespace {

using nlohmann::json;

// Columns that hold text; every other one is a number (or null when empty).
bool is_text_column(const std::string& name) {
  return name == "zone" || name == "gaze_source" || name == "kind" || name == "state";
}

void add_csv_row(const std::string& header, const std::string& row, json* out) {
  const auto names = csv::split(header);
  const auto fields = csv::split(row);
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string f = i < fields.size() ? fields[i] : "";
    if (is_text_column(names[i])) (*out)[names[i]] = f;
    else if (const auto v = csv::parse(f))  // whole numbers as integers (frame, counts)
      (*out)[names[i]] = std::floor(*v) == *v && std::abs(*v) < 1e15 ? json(int64_t(*v)) : json(*v);
    else (*out)[names[i]] = nullptr;
  }
}

json latency(const LatencySummary& l) {
  return {{"count", l.count}, {"p50_ms", l.p50_ms}, {"p99_ms", l.p99_ms}, {"max_ms", l.max_ms}};
}

}  // namespace

double unix_ms_now() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string pose_json(const std::string& rig, const PoseRow& row, bool processed,
                      std::optional<double> capture_unix_ms, std::optional<double> latency_ms) {
  json j;
  j["rig"] = rig;
  add_csv_row(std::string(kPosesHeader) + "," + kPosesExtraHeader, format_pose_row(row), &j);
  j["processed"] = processed ? 1 : 0;
  if (capture_unix_ms) j["capture_ms"] = *capture_unix_ms;
  if (latency_ms) j["latency_ms"] = *latency_ms;
  return j.dump();
}

std::string event_json(const std::string& rig, const Event& e) {
  json j;
  j["rig"] = rig;
  add_csv_row(kEventsCsvHeader, format_event_csv_row(e), &j);
  return j.dump();
}

std::string status_json(const RigStatus& s) {
  json j = {{"rig", s.rig},
            {"state", s.state},
            {"fps", s.fps},
            {"captured", s.captured},
            {"processed", s.processed},
            {"dropped", s.dropped},
            {"unpaired", s.unpaired},
            {"stalls", s.stalls},
            {"frame", s.frame},
            {"tracker", s.tracker},
            {"latency", latency(s.latency)},
            {"latency_total", latency(s.latency_total)},
            {"mqtt_dropped", s.mqtt_dropped},
            {"mqtt_denied", s.mqtt_denied},
            {"mqtt_queued", s.mqtt_queued},
            {"time_ms", unix_ms_now()}};
  if (!s.error.empty()) j["error"] = s.error;
  return j.dump();
}

}  // namespace gazeflow
