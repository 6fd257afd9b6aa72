// The summary.json keys "statistics" (SessionStatistics of the distraction analytics) and
// "gaze" (GazeSummary), laid out as docs/formats.md describes.
#pragma once
#include "engine/analytics/session_statistics.h"
#include "host/io/json.h"
#include "host/run/summary.h"

namespace gazeflow {

// Each writes one JSON object at the writer's position (after a key or in an array).
void write_statistics_json(json::JsonWriter& w, const SessionStatistics& s);
void write_gaze_json(json::JsonWriter& w, const GazeSummary& g);

}  // namespace gazeflow
