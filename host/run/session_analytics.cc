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
  std::vector<Event> completed;
  if (Status s = monitor_->add(gaze_sample(r), &completed, nullptr); !s.ok())
    return Status::Error(events_.path() + ": analytics: " + s.message());
  return write(completed);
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
