// A one-paragraph, human-readable summary of a session's distraction statistics (PRC,
// eyes-off-road time, the most glanced-at zones, event counts), as `gazeflow demo` prints it.
#pragma once
#include <string>

#include "engine/analytics/session_statistics.h"

namespace gazeflow {

// One line ending in '\n'; at most `top_zones` zones, the most glances first.
std::string distraction_summary(const SessionStatistics& s, int top_zones = 3);

}  // namespace gazeflow
