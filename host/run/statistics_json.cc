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

void write_blinks(json::JsonWriter& w, const BlinkParameters& b) {
  w.key("blink_parameters").begin_object();
  w.key("count").value(b.count);
  w.key("rate_per_min").value(b.rate_per_min);
  w.key("duration_mean_s").value(b.duration_mean_s);
  w.key("duration_p90_s").value(b.duration_p90_s);
  w.key("closing_mean_s").value(b.closing_mean_s);
  w.key("reopening_mean_s").value(b.reopening_mean_s);
  w.key("avr_mean_s").value(b.avr_mean_s);
  w.key("long_share").value(b.long_share);
  w.end_object();
}

// PERCLOS, blink parameters and fatigue counts (docs/analytics.md "Fatigue"); minutes and
// episodes for the session only.
void write_fatigue(json::JsonWriter& w, const FatigueStatistics& f, bool session) {
  w.key("fatigue").begin_object();
  w.key("perclos").value(f.perclos);
  w.key("perclos_p70").value(f.perclos_p70);
  w.key("closure_mean").value(f.closure_mean);
  w.key("perclos_window_max").value(f.perclos_window_max);
  w.key("closure_known_frames").value(f.closure_known_frames);
  write_blinks(w, f.blinks);
  w.key("microsleeps").value(f.microsleeps);
  w.key("sleeps").value(f.sleeps);
  w.key("nods").value(f.nods);
  w.key("unresponsive").value(f.unresponsive);
  w.key("closed_max_s").value(f.closed_max_s);
  if (session) {
    w.key("minutes").begin_array();
    for (const FatigueMinute& m : f.minutes) {
      w.begin_object();
      w.key("minute").value(m.minute);
      w.key("blinks").value(m.blinks);
      w.key("blink_rate_per_min").value(m.blink_rate_per_min);
      w.key("blink_duration_mean_s").value(m.blink_duration_mean_s);
      w.key("long_blink_share").value(m.long_blink_share);
      w.key("perclos").value(m.perclos);
      w.end_object();
    }
    w.end_array();
    w.key("episodes").begin_array();
    for (const FatigueEpisode& e : f.episodes) {
      w.begin_object();
      w.key("kind").value(e.kind);
      w.key("start_frame").value(e.start_frame);
      w.key("start_s").value(e.start_s);
      w.key("end_frame").value(e.end_frame);
      w.key("end_s").value(e.end_s);
      w.key("value").value(e.value);
      w.key("head_drop_deg").value(e.head_drop_deg);
      w.end_object();
    }
    w.end_array();
  }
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
  w.key("perclos").value(s.fatigue.perclos);
  w.key("perclos_window_max").value(s.fatigue.perclos_window_max);
  write_zones(w, s.zones);
  write_event_counts(w, s.event_counts);
  write_fatigue(w, s.fatigue, true);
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
    write_fatigue(w, t.fatigue, false);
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
