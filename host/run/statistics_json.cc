// SessionStatistics and GazeSummary as JSON objects (NaN -> null through JsonWriter).
#include "host/run/statistics_json.h"

#include "engine/analytics/event.h"
#include "engine/gaze/gaze_result.h"

namespace gazeflow {
namespace {

void write_zones(json::JsonWriter& w, const std::vector<ZoneStats>& zones) {
  w.key("zones").begin_array();
  for (const ZoneStats& z : zones) {
    w.begin_object();
    w.key("zone").value(z.zone);
    w.key("dwell_s").value(z.dwell_s);
    w.key("glances").value(z.glances);
    w.key("glance_total_s").value(z.glance_total_s);
    w.key("glance_mean_s").value(z.glance_mean_s);
    w.key("glance_max_s").value(z.glance_max_s);
    w.key("glance_frequency_per_min").value(z.glance_frequency_per_min);
    w.end_object();
  }
  w.end_array();
}

// Every kind appears, zero when none completed, so readers need not guess what is missing.
void write_event_counts(json::JsonWriter& w, const std::map<std::string, int>& counts) {
  std::map<std::string, int> all = counts;
  for (const char* k : event_kind::kAll) all.emplace(k, 0);
  w.key("event_counts").begin_object();
  for (const auto& [kind, n] : all) w.key(kind).value(n);
  w.end_object();
}

}  // namespace

void write_statistics_json(json::JsonWriter& w, const SessionStatistics& s) {
  w.begin_object();
  w.key("frames").value(s.frames);
  w.key("valid_frames").value(s.valid_frames);
  w.key("duration_s").value(s.duration_s);
  w.key("valid_s").value(s.valid_s);
  w.key("prc").value(s.prc);
  w.key("prc_window_min").value(s.prc_window_min);
  w.key("prc_window_max").value(s.prc_window_max);
  w.key("eyes_off_road_s").value(s.eyes_off_road_s);
  w.key("blinks").value(s.blinks);
  w.key("blink_rate_per_min").value(s.blink_rate_per_min);
  w.key("closed_s").value(s.closed_s);
  write_zones(w, s.zones);
  write_event_counts(w, s.event_counts);
  w.key("tasks").begin_array();
  for (const TaskStats& t : s.tasks) {
    w.begin_object();
    w.key("label").value(t.label);
    w.key("start_s").value(t.start_s);
    w.key("end_s").value(t.end_s);  // null: an instantaneous task
    w.key("frames").value(t.frames);
    w.key("valid_frames").value(t.valid_frames);
    w.key("prc").value(t.prc);
    w.key("eyes_off_road_s").value(t.eyes_off_road_s);
    write_zones(w, t.zones);
    w.key("reaction_zone").value(t.reaction_zone);
    w.key("reaction_s").value(t.reaction_s);
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

void write_gaze_json(json::JsonWriter& w, const GazeSummary& g) {
  w.begin_object();
  w.key("ocular_radius_mm").value(g.ocular_radius_mm);
  w.key("radius_converged").value(g.radius_converged);
  w.key("frames").begin_object();
  for (GazeSource src : {GazeSource::kNone, GazeSource::kEyes, GazeSource::kHeld,
                         GazeSource::kHead}) {
    const char* name = src == GazeSource::kNone ? "none" : gaze_source_name(src);
    w.key(name).value(g.frames_by_source[static_cast<int>(src)]);
  }
  w.end_object();
  w.end_object();
}

}  // namespace gazeflow
