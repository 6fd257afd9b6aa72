// Session and per-task statistics: PRC, eyes-off-road time, per-zone glance statistics
// (ISO 15007-1), blinks, event counts and reaction times, computed from the glances.
#pragma once
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "engine/analytics/analytics_options.h"
#include "engine/analytics/fatigue_statistics.h"
#include "engine/analytics/glance_tracker.h"
#include "engine/analytics/task_timeline.h"

namespace gazeflow {

struct ZoneStats {
  std::string zone;
  double dwell_s = 0;         // on the zone itself: bridged gaps in, transitions out
  int glances = 0;
  double glance_total_s = 0;  // transitions + dwells
  double glance_mean_s = NAN;
  double glance_max_s = 0;
  double glance_frequency_per_min = NAN;  // glances per valid minute
};

struct TaskStats {
  std::string label;
  double start_s = 0, end_s = NAN;
  int frames = 0, valid_frames = 0;  // frames with start_s <= time < end_s
  // Interval statistics over those frames (NaN / empty for an instantaneous task or an
  // interval without frames); glances clipped to them.
  double prc = NAN;
  double eyes_off_road_s = NAN;
  std::vector<ZoneStats> zones;
  // From start_s to the first dwell frame on reaction_zone at or after start_s; NaN if never.
  double reaction_s = NAN;
  std::string reaction_zone;
  FatigueStatistics fatigue;  // over the same frames; no minutes or episodes
};

struct SessionStatistics {
  int frames = 0, valid_frames = 0;
  double duration_s = 0, valid_s = 0;  // first frame to the end of the last; valid frames
  double prc = NAN;                    // road-centre frames / valid frames
  double prc_window_min = NAN, prc_window_max = NAN;  // over judged sliding windows
  double eyes_off_road_s = 0;          // duration of the off-road glances
  int blinks = 0;
  double blink_rate_per_min = NAN;     // per minute of session
  double closed_s = 0;                 // total eyes-closed time
  std::vector<ZoneStats> zones;        // zones with glances, by name
  std::map<std::string, int> event_counts;  // completed events by kind
  std::vector<TaskStats> tasks;        // in timeline order
  FatigueStatistics fatigue;           // docs/analytics.md "Fatigue"
};

// Frames of the session or of a task interval.
struct FrameCounts {
  int frames = 0, valid = 0, centre = 0;  // all, valid, on the road-centre zone
  double first_s = NAN, last_s = NAN;     // times of the first and last frame counted
  void add(double time_s, bool is_valid, bool on_centre);
};

// Per-zone statistics of the glances clipped to [from_s, to_s), sorted by zone; a glance
// counts when any of it lies inside. valid_minutes scales the glance frequency.
std::vector<ZoneStats> zone_statistics(const std::vector<Glance>& glances, double from_s,
                                       double to_s, double valid_minutes);
// Seconds of off-road glances (transitions included) inside [from_s, to_s).
double eyes_off_road_s(const std::vector<Glance>& glances, const AnalyticsOptions& options,
                       double from_s, double to_s);
// dwell_start_s - start_s of the first glance at `zone` whose dwell starts at or after
// start_s; NaN if none.
double reaction_time_s(const std::vector<Glance>& glances, const std::string& zone, double start_s);
// A task's statistics from its frame counts and the session's glances (in time order).
TaskStats task_statistics(const TaskInterval& task, const FrameCounts& counts,
                          const std::vector<Glance>& glances, const AnalyticsOptions& options,
                          double period_s);

}  // namespace gazeflow
