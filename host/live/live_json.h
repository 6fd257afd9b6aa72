// The JSON payloads of gazeflow live's MQTT topics (docs/live.md): a poses.csv row with the
// same column names, an events.csv row, a rig's status.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include "engine/analytics/event.h"
#include "host/io/poses_csv.h"
#include "host/live/latency_stats.h"

namespace gazeflow {

// What one rig reports on gazeflow/<rig>/status (retained) and in OUT/<rig>/live.json.
struct RigStatus {
  std::string rig;
  // starting, running, stalled (no frame for --stall-after), ended, failed; the broker's
  // last will says offline.
  std::string state = "starting";
  double fps = 0;            // results per second over the last status period
  int64_t captured = 0;      // frames the capture delivered
  int64_t processed = 0;     // frames tracked (a result each)
  int64_t dropped = 0;       // captured but dropped unprocessed (tracking fell behind)
  int64_t unpaired = 0;      // camera images with no partner image near them in time
  int stalls = 0;            // times the rig went stalled
  int frame = -1;            // last frame tracked
  std::string tracker;       // its tracker state
  LatencySummary latency;        // capture -> published, frames of the last period
  LatencySummary latency_total;  // the same over the whole run
  int64_t mqtt_dropped = 0;      // pose messages dropped while the broker was away
  int64_t mqtt_denied = 0;       // event and status messages the broker refused (its ACL)
  int64_t mqtt_queued = 0;       // event and status messages waiting for the broker
  std::string error;
};

// Milliseconds since the Unix epoch (the clock message timestamps use).
double unix_ms_now();

// The row under poses.csv's column names (NaN and empty fields as null), plus "rig",
// "processed" (0 for the row of a frame that was dropped or missing), and for a processed
// frame "capture_ms" (Unix ms of its capture) and "latency_ms" (capture -> publish).
std::string pose_json(const std::string& rig, const PoseRow& row, bool processed,
                      std::optional<double> capture_unix_ms, std::optional<double> latency_ms);
// The row under events.csv's column names, plus "rig".
std::string event_json(const std::string& rig, const Event& e);
std::string status_json(const RigStatus& s);

}  // namespace gazeflow
