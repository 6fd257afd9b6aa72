// DistractionMonitor: feeds each sample through the glance, closure, window and event state
// machines in a fixed order.
#include "engine/analytics/distraction_monitor.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

Status DistractionMonitor::Create(const AnalyticsOptions& options, std::vector<TaskInterval> tasks,
                                  std::unique_ptr<DistractionMonitor>* out) {
  if (Status s = options.Check(); !s.ok()) return s;
  for (const TaskInterval& t : tasks)
    if (Status s = t.Check(); !s.ok()) return s;
  out->reset(new DistractionMonitor(options, std::move(tasks)));
  return Status::Ok();
}

DistractionMonitor::DistractionMonitor(const AnalyticsOptions& options,
                                       std::vector<TaskInterval> tasks)
    : options_(options),
      tasks_(std::move(tasks)),
      glances_(options.glance_gap_s),
      blinks_(options.closed_below, options.eyes_closed_s),
      long_distraction_(options.glance_gap_s, options.long_distraction_s),
      off_road_window_(options.time_sharing_window_s),
      prc_window_(options.prc_window_s, options.prc_min_coverage),
      time_sharing_(event_kind::kVisualTimeSharing, true),
      prc_low_(event_kind::kPrcLow, false),
      prc_high_(event_kind::kPrcHigh, true),
      fatigue_(options, tasks_),
      task_frames_(tasks_.size()) {}

Status DistractionMonitor::add(const GazeSample& s, std::vector<Event>* completed,
                               std::vector<Event>* onsets) {
  if (finished_) return Status::Error("sample after the end of the session");
  if (!std::isfinite(s.time_s))
    return Status::Error("frame " + std::to_string(s.frame) + ": time_s is not finite");
  if (has_prev_ && (s.time_s <= prev_s_ || s.frame <= prev_frame_))
    return Status::Error("frame " + std::to_string(s.frame) +
                         ": frame and time_s must come after the previous sample's");
  has_prev_ = true, prev_frame_ = s.frame, prev_s_ = s.time_s;
  period_.add(s.time_s);
  const double p = period_.period_s();
  std::vector<Event> done, crossed;

  const bool centre = s.valid && s.zone == options_.road_centre_zone;
  session_.add(s.time_s, s.valid, centre);
  for (size_t i = 0; i < tasks_.size(); ++i) {
    const TaskInterval& t = tasks_[i];
    if (!t.instantaneous() && s.time_s >= t.start_s - kTimeEpsilon &&
        s.time_s < t.end_s - kTimeEpsilon)
      task_frames_[i].add(s.time_s, s.valid, centre);
  }
  blinks_.add(s, p, &done, &crossed);

  std::vector<Glance> closed;
  glances_.add(s, p, &closed);
  closed_glances(closed, p, &done, &crossed);
  bool distracted = false;  // for the driver state
  if (const std::optional<Glance> g = glances_.open(p)) {
    distracted = !options_.is_road(g->zone) && reaches(g->duration_s(), options_.off_road_glance_s);
    if (options_.is_road(g->zone)) {
      long_distraction_.road(p, &done);
    } else {
      if (off_road_onset_frame_ != g->first_frame &&
          reaches(g->duration_s(), options_.off_road_glance_s)) {
        off_road_onset_frame_ = g->first_frame;
        crossed.push_back({g->first_frame, g->start_s, -1, NAN, event_kind::kOffRoadGlance,
                           g->zone, g->duration_s()});
      }
      long_distraction_.off_road(*g, p, &done, &crossed);
      off_road_window_.update(*g);
    }
  } else {
    const double next = glances_.pending_transition_s();
    long_distraction_.idle(std::isnan(next) ? s.time_s + p : next, p, &done);
  }

  const double off_road = off_road_window_.seconds(s.time_s, p);
  time_sharing_.update(s, p, reaches(off_road, options_.time_sharing_s), off_road, &done, &crossed);

  const double prc = prc_window_.add(s.time_s, p, s.valid, centre);
  if (!std::isnan(prc)) {
    prc_min_ = std::isnan(prc_min_) ? prc : std::min(prc_min_, prc);
    prc_max_ = std::isnan(prc_max_) ? prc : std::max(prc_max_, prc);
  }
  prc_low_.update(s, p, prc < options_.prc_low, prc, &done, &crossed);
  prc_high_.update(s, p, prc > options_.prc_high, prc, &done, &crossed);

  const bool is_distracted = distracted || long_distraction_.reported();
  if (options_.fatigue) {
    fatigue_.add(s, p, &done, &crossed);
    state_ = fatigue_.state(is_distracted);
  } else {
    state_ = !s.face ? DriverState::kUnknown
             : is_distracted ? DriverState::kDistracted : DriverState::kAlert;
  }
  count(done, completed);
  if (onsets) onsets->insert(onsets->end(), crossed.begin(), crossed.end());
  return Status::Ok();
}

void DistractionMonitor::closed_glances(const std::vector<Glance>& closed, double period_s,
                                        std::vector<Event>* completed,
                                        std::vector<Event>* onsets) {
  for (const Glance& g : closed) {
    history_.push_back(g);
    if (options_.is_road(g.zone)) continue;
    if (reaches(g.duration_s(), options_.off_road_glance_s))
      completed->push_back({g.first_frame, g.start_s, g.last_frame, g.end_s,
                            event_kind::kOffRoadGlance, g.zone, g.duration_s()});
    long_distraction_.off_road(g, period_s, completed, onsets);
    off_road_window_.update(g);
  }
}

void DistractionMonitor::finish(std::vector<Event>* completed) {
  if (finished_) return;
  finished_ = true;
  const double p = period_.period_s();
  std::vector<Event> done, ignored_onsets;
  blinks_.finish(p, &done);
  std::vector<Glance> closed;
  glances_.finish(p, &closed);
  closed_glances(closed, p, &done, &ignored_onsets);
  long_distraction_.finish(p, &done);
  time_sharing_.finish(p, &done);
  prc_low_.finish(p, &done);
  prc_high_.finish(p, &done);
  if (options_.fatigue) fatigue_.finish(&done);
  count(done, completed);
}

void DistractionMonitor::count(const std::vector<Event>& events, std::vector<Event>* out) {
  for (const Event& e : events) ++event_counts_[e.kind];
  if (out) out->insert(out->end(), events.begin(), events.end());
}

SessionStatistics DistractionMonitor::statistics() const {
  const double p = period_.period_s();
  std::vector<Glance> glances = history_;
  if (const std::optional<Glance> g = glances_.open(p)) glances.push_back(*g);

  SessionStatistics st;
  st.frames = session_.frames, st.valid_frames = session_.valid;
  if (session_.frames > 0) st.duration_s = session_.last_s + p - session_.first_s;
  st.valid_s = session_.valid * p;
  if (session_.valid > 0) st.prc = static_cast<double>(session_.centre) / session_.valid;
  st.prc_window_min = prc_min_, st.prc_window_max = prc_max_;
  st.eyes_off_road_s = eyes_off_road_s(glances, options_, -INFINITY, INFINITY);
  st.blinks = blinks_.blinks();
  if (st.duration_s > 0) st.blink_rate_per_min = st.blinks / (st.duration_s / 60);
  st.closed_s = blinks_.closed_s(p);
  st.zones = zone_statistics(glances, -INFINITY, INFINITY, st.valid_s / 60);
  st.event_counts = event_counts_;
  st.fatigue = fatigue_.statistics();
  for (size_t i = 0; i < tasks_.size(); ++i) {
    st.tasks.push_back(task_statistics(tasks_[i], task_frames_[i], glances, options_, p));
    st.tasks.back().fatigue = fatigue_.task_statistics(i);
  }
  return st;
}

}  // namespace gazeflow
