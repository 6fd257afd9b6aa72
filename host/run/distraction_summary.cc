// The distraction summary paragraph.
#include "host/run/distraction_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gazeflow {
namespace {

std::string fixed(double v, const char* spec) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

}  // namespace

std::string distraction_summary(const SessionStatistics& s, int top_zones) {
  std::string o = "distraction: PRC " + fixed(100 * s.prc, "%.1f") + "% of " +
                  std::to_string(s.valid_frames) + " frames with a gaze (of " +
                  std::to_string(s.frames) + "), eyes off road " +
                  fixed(s.eyes_off_road_s, "%.1f") + " s";
  std::vector<ZoneStats> zones = s.zones;
  // Most glances first; equal counts by name, so the line does not depend on the sort.
  std::stable_sort(zones.begin(), zones.end(), [](const ZoneStats& a, const ZoneStats& b) {
    return a.glances != b.glances ? a.glances > b.glances : a.zone < b.zone;
  });
  if (zones.size() > static_cast<size_t>(std::max(top_zones, 0))) zones.resize(top_zones);
  o += "; glances:";
  if (zones.empty()) o += " none";
  for (size_t i = 0; i < zones.size(); ++i)
    o += (i ? ", " : " ") + zones[i].zone + " " + std::to_string(zones[i].glances) + " (" +
         fixed(zones[i].glance_total_s, "%.1f") + " s)";
  o += "; events:";
  bool any = false;
  for (const auto& [kind, n] : s.event_counts) {
    if (n == 0) continue;
    o += (any ? ", " : " ") + kind + " " + std::to_string(n);
    any = true;
  }
  if (!any) o += " none";
  return o + ".\n";
}

}  // namespace gazeflow
