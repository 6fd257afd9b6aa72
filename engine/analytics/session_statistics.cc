// Glance clipping and the per-zone, per-task aggregates.
#include "engine/analytics/session_statistics.h"

#include <algorithm>

#include "engine/analytics/frame_period.h"

namespace gazeflow {
namespace {

double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

}  // namespace

void FrameCounts::add(double time_s, bool is_valid, bool on_centre) {
  if (frames == 0) first_s = time_s;
  last_s = time_s;
  ++frames, valid += is_valid, centre += on_centre;
}

std::vector<ZoneStats> zone_statistics(const std::vector<Glance>& glances, double from_s,
                                       double to_s, double valid_minutes) {
  std::map<std::string, ZoneStats> by_zone;
  for (const Glance& g : glances) {
    const double d = overlap(g.start_s, g.end_s, from_s, to_s);
    if (d <= kTimeEpsilon) continue;
    ZoneStats& z = by_zone[g.zone];
    z.zone = g.zone;
    ++z.glances;
    z.glance_total_s += d;
    z.glance_max_s = std::max(z.glance_max_s, d);
    z.dwell_s += overlap(g.dwell_start_s, g.end_s, from_s, to_s);
  }
  std::vector<ZoneStats> out;
  for (auto& [name, z] : by_zone) {
    z.glance_mean_s = z.glance_total_s / z.glances;
    if (valid_minutes > 0) z.glance_frequency_per_min = z.glances / valid_minutes;
    out.push_back(z);
  }
  return out;
}

double eyes_off_road_s(const std::vector<Glance>& glances, const AnalyticsOptions& options,
                       double from_s, double to_s) {
  double sum = 0;
  for (const Glance& g : glances)
    if (!options.is_road(g.zone)) sum += overlap(g.start_s, g.end_s, from_s, to_s);
  return sum;
}

double reaction_time_s(const std::vector<Glance>& glances, const std::string& zone,
                       double start_s) {
  for (const Glance& g : glances)
    if (g.zone == zone && g.dwell_start_s >= start_s - kTimeEpsilon)
      return std::max(0.0, g.dwell_start_s - start_s);
  return NAN;
}

TaskStats task_statistics(const TaskInterval& task, const FrameCounts& counts,
                          const std::vector<Glance>& glances, const AnalyticsOptions& options,
                          double period_s) {
  TaskStats t;
  t.label = task.label;
  t.start_s = task.start_s, t.end_s = task.end_s;
  t.reaction_zone = task.zone;
  if (!task.zone.empty()) t.reaction_s = reaction_time_s(glances, task.zone, task.start_s);
  if (task.instantaneous() || counts.frames == 0) return t;
  t.frames = counts.frames, t.valid_frames = counts.valid;
  if (counts.valid > 0) t.prc = static_cast<double>(counts.centre) / counts.valid;
  // Clipped to the task's frames, not to its nominal times (those fall between frames).
  const double from = counts.first_s, to = counts.last_s + period_s;
  t.eyes_off_road_s = eyes_off_road_s(glances, options, from, to);
  t.zones = zone_statistics(glances, from, to, counts.valid * period_s / 60);
  return t;
}

}  // namespace gazeflow
