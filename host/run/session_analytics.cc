// FrameResult -> GazeSample -> DistractionMonitor -> events.csv, plus the gaze counters.
#include "host/run/session_analytics.h"

#include <cmath>

namespace gazeflow {

GazeSample gaze_sample(const FrameResult& r) {
  GazeSample g;
  g.frame = r.frame;
  g.time_s = r.time_s;
  g.valid = r.success && r.gaze.source != GazeSource::kNone;
  if (g.valid) g.zone = r.gaze.zone_name;
  double sum = 0;
  int known = 0;
  for (double v : r.gaze.eye_open)
    if (!std::isnan(v)) sum += v, ++known;
  if (known > 0) g.eye_open = sum / known;
  g.face = r.success;
  if (r.success) {
    g.closure = r.gaze.closure_combined;
    g.head_yaw_deg = r.rotation.yaw_deg;
    g.head_pitch_deg = r.rotation.pitch_deg;
    // Eye angles only where the eyes were measured: a held or head-only gaze does not move.
    if (r.gaze.source == GazeSource::kEyes) {
      g.eye_yaw_deg = r.gaze.eye_yaw_deg;
      g.eye_pitch_deg = r.gaze.eye_pitch_deg;
    }
  }
  return g;
}

Status SessionAnalytics::open(const std::string& events_path, const AnalyticsOptions& options,
                              std::vector<TaskInterval> tasks) {
  if (Status s = DistractionMonitor::Create(options, std::move(tasks), &monitor_); !s.ok())
    return Status::Error(events_path + ": analytics: " + s.message());
  return events_.open(events_path);
}

Status SessionAnalytics::add(const FrameResult& r) {
  if (!monitor_) return Status::Error("session analytics used before open()");
  const GazeResult& g = r.gaze;
  ++gaze_.frames_by_source[static_cast<int>(g.source)];
  if (g.source != GazeSource::kNone) {
    gaze_.has_gaze = true;
    gaze_.ocular_radius_mm = g.ocular_radius_mm;
    gaze_.radius_converged = g.radius_converged;
  }
  std::vector<Event> completed, onsets;
  if (Status s = monitor_->add(gaze_sample(r), &completed, on_onset_ ? &onsets : nullptr); !s.ok())
    return Status::Error(events_.path() + ": analytics: " + s.message());
  if (Status s = write(completed); !s.ok()) return s;
  for (const Event& e : onsets) on_onset_(e);
  return Status::Ok();
}

Status SessionAnalytics::finish() {
  if (!monitor_ || finished_) return Status::Ok();
  finished_ = true;
  std::vector<Event> completed;
  monitor_->finish(&completed);
  return write(completed);
}

Status SessionAnalytics::write(const std::vector<Event>& events) {
  for (const Event& e : events) {
    if (Status s = events_.write(e); !s.ok()) return s;
    ++events_written_;
    if (on_event_) on_event_(e);
  }
  return Status::Ok();
}

}  // namespace gazeflow
