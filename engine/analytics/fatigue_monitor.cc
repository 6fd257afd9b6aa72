// FatigueMonitor: feeds each sample through the closure, nod, unresponsive and PERCLOS state
// machines in a fixed order and keeps the counts the statistics are made from.
#include "engine/analytics/fatigue_monitor.h"

#include <algorithm>

#include "engine/analytics/frame_period.h"

namespace gazeflow {
namespace {

// The closure levels of PERCLOS (perclos_window.h).
constexpr double kP80 = 0.8, kP70 = 0.7;
constexpr double kMinute_s = 60;

}  // namespace

void FatigueMonitor::Counts::add(double time_s, double closure, double window_p80) {
  if (frames == 0) first_s = time_s;
  last_s = time_s;
  ++frames;
  if (!std::isnan(closure)) ++known, p80 += closure >= kP80, p70 += closure >= kP70, sum += closure;
  if (!std::isnan(window_p80))
    window_max = std::isnan(window_max) ? window_p80 : std::max(window_max, window_p80);
}

FatigueMonitor::FatigueMonitor(const AnalyticsOptions& options, std::vector<TaskInterval> tasks)
    : o_(options),
      tasks_(std::move(tasks)),
      episodes_({options.closed_at, options.open_below, options.shut_at, options.closure_gap_s,
                 options.closure_bridge_above, options.microsleep_s, options.sleep_s}),
      nods_({options.nod_drop_deg, options.nod_baseline_s, options.nod_closed_share,
             options.closed_at}),
      unresponsive_({options.unresponsive_s, options.unresponsive_levels, options.still_head_deg,
                     options.still_eye_deg, options.still_smooth_s, options.lost_drop_deg,
                     options.lost_drop_s}),
      perclos_(options.perclos_window_s, options.perclos_min_coverage),
      perclos_high_(event_kind::kPerclosHigh, true),
      task_counts_(tasks_.size()) {}

void FatigueMonitor::add(const GazeSample& s, double period_s, std::vector<Event>* completed,
                         std::vector<Event>* onsets) {
  if (finished_) return;
  has_sample_ = true, face_ = s.face, last_s_ = s.time_s, period_s_ = period_s;
  std::vector<Event> done, crossed;

  std::vector<ClosureEpisode> ended, blinks;
  episodes_.add(s, period_s, &ended, &blinks, &crossed);
  closure_events(ended, &done);
  blinks_.insert(blinks_.end(), blinks.begin(), blinks.end());
  nods_.add(s, period_s, &done);
  const bool closed_down = episodes_.in_episode() && nods_.drop_deg() >= o_.nod_drop_deg;
  unresponsive_.add(s, period_s, closed_down, &done, &crossed);

  const PerclosWindow::Value w = perclos_.add(s.time_s, period_s, s.closure);
  p80_ = w.p80;
  perclos_high_.update(s, period_s, w.p80 > o_.perclos_high, w.p80, &done, &crossed);

  session_.add(s.time_s, s.closure, w.p80);
  for (size_t i = 0; i < tasks_.size(); ++i) {
    const TaskInterval& t = tasks_[i];
    if (!t.instantaneous() && s.time_s >= t.start_s - kTimeEpsilon &&
        s.time_s < t.end_s - kTimeEpsilon)
      task_counts_[i].add(s.time_s, s.closure, w.p80);
  }
  const size_t minute =
      static_cast<size_t>(std::floor((s.time_s - session_.first_s) / kMinute_s + 1e-9));
  if (minutes_.size() <= minute) minutes_.resize(minute + 1);
  minutes_[minute].add(s.time_s, s.closure, w.p80);

  completed_events(done, completed);
  if (onsets) onsets->insert(onsets->end(), crossed.begin(), crossed.end());
}

void FatigueMonitor::finish(std::vector<Event>* completed) {
  if (finished_) return;
  finished_ = true;
  std::vector<Event> done;
  std::vector<ClosureEpisode> ended, blinks;
  episodes_.finish(period_s_, &ended, &blinks);
  closure_events(ended, &done);
  blinks_.insert(blinks_.end(), blinks.begin(), blinks.end());
  nods_.finish();
  unresponsive_.finish(period_s_, &done);
  perclos_high_.finish(period_s_, &done);
  completed_events(done, completed);
}

void FatigueMonitor::closure_events(const std::vector<ClosureEpisode>& ended,
                                    std::vector<Event>* done) {
  for (const ClosureEpisode& e : ended) {
    closed_max_s_ = std::max(closed_max_s_, e.duration_s());
    if (e.kind == kBlinkKind) continue;
    done->push_back({e.first_frame, e.start_s, e.last_frame, e.end_s, e.kind, "", e.duration_s()});
    head_drops_.push_back(e.head_drop_deg);
  }
}

void FatigueMonitor::completed_events(const std::vector<Event>& events,
                                      std::vector<Event>* completed) {
  for (const Event& e : events) {
    if (e.kind == event_kind::kPerclosHigh) continue;
    FatigueEpisode f{e.kind, e.start_frame, e.end_frame, e.start_s, e.end_s, e.value, NAN};
    if (e.kind == event_kind::kNod) {
      f.head_drop_deg = e.value;
      drowsy_end_s_ = e.end_s;
    } else if (e.kind == event_kind::kMicrosleep || e.kind == event_kind::kSleep) {
      drowsy_end_s_ = e.end_s;
      if (!head_drops_.empty()) f.head_drop_deg = head_drops_.front(), head_drops_.pop_front();
    }
    episodes_list_.push_back(f);
  }
  if (completed) completed->insert(completed->end(), events.begin(), events.end());
}

FatigueStatistics FatigueMonitor::statistics() const { return summary(session_, true); }

FatigueStatistics FatigueMonitor::task_statistics(size_t i) const {
  if (tasks_[i].instantaneous()) return {};
  return summary(task_counts_[i], false);
}

FatigueStatistics FatigueMonitor::summary(const Counts& c, bool whole_session) const {
  FatigueStatistics st;
  st.frames = c.frames, st.closure_known_frames = c.known;
  if (c.frames == 0) return st;
  if (c.known > 0) {
    st.perclos = static_cast<double>(c.p80) / c.known;
    st.perclos_p70 = static_cast<double>(c.p70) / c.known;
    st.closure_mean = std::clamp(c.sum / c.known, 0.0, 1.0);
  }
  st.perclos_window_max = c.window_max;
  // Blinks and events that start in the counted frames.
  const double from = c.first_s - kTimeEpsilon, to = c.last_s + period_s_ - kTimeEpsilon;
  auto inside = [&](double t) { return t >= from && t < to; };
  // The blink awaiting its reopening counts too (its reopening still unknown).
  std::vector<const ClosureEpisode*> all;
  for (const ClosureEpisode& b : blinks_) all.push_back(&b);
  if (const std::optional<ClosureEpisode>& p = episodes_.pending_blink()) all.push_back(&*p);
  std::vector<const ClosureEpisode*> blinks;
  for (const ClosureEpisode* b : all)
    if (inside(b->start_s)) blinks.push_back(b);
  const double minutes = (c.last_s + period_s_ - c.first_s) / kMinute_s;
  st.blinks = blink_parameters(blinks, minutes, o_.long_blink_s);
  for (const FatigueEpisode& e : episodes_list_) {
    if (!inside(e.start_s)) continue;
    st.microsleeps += e.kind == event_kind::kMicrosleep;
    st.sleeps += e.kind == event_kind::kSleep;
    st.nods += e.kind == event_kind::kNod;
    st.unresponsive += e.kind == event_kind::kUnresponsive;
  }
  for (const ClosureEpisode* b : blinks) st.closed_max_s = std::max(st.closed_max_s, b->duration_s());
  for (const FatigueEpisode& e : episodes_list_)
    if ((e.kind == event_kind::kMicrosleep || e.kind == event_kind::kSleep) && inside(e.start_s))
      st.closed_max_s = std::max(st.closed_max_s, e.value);
  if (const std::optional<ClosureEpisode> open = episodes_.open(); open && inside(open->start_s))
    st.closed_max_s = std::max(st.closed_max_s, open->duration_s());
  if (!whole_session) return st;

  st.episodes = episodes_list_;
  for (size_t m = 0; m < minutes_.size(); ++m) {
    const Counts& mc = minutes_[m];
    FatigueMinute row;
    row.minute = static_cast<int>(m);
    if (mc.known > 0) row.perclos = static_cast<double>(mc.p80) / mc.known;
    const double m_from = c.first_s + m * kMinute_s;
    const double span_s = std::min(kMinute_s, c.last_s + period_s_ - m_from);
    std::vector<const ClosureEpisode*> in_minute;
    for (const ClosureEpisode* b : all)
      if (b->start_s >= m_from - kTimeEpsilon && b->start_s < m_from + kMinute_s - kTimeEpsilon)
        in_minute.push_back(b);
    const BlinkParameters bp = blink_parameters(in_minute, span_s / kMinute_s, o_.long_blink_s);
    row.blinks = bp.count;
    row.blink_rate_per_min = bp.rate_per_min;
    row.blink_duration_mean_s = bp.duration_mean_s;
    row.long_blink_share = bp.long_share;
    st.minutes.push_back(row);
  }
  return st;
}

DriverState FatigueMonitor::state(bool distracted) const {
  if (!has_sample_) return DriverState::kUnknown;
  if (unresponsive_.active()) return DriverState::kUnresponsive;
  if (!face_) return DriverState::kUnknown;
  if (episodes_.in_episode() && reaches(episodes_.open_s(period_s_), o_.microsleep_s))
    return DriverState::kAsleep;
  const bool recent = !std::isnan(drowsy_end_s_) &&
                      last_s_ + period_s_ - drowsy_end_s_ <= o_.drowsy_hold_s + kTimeEpsilon;
  if (p80_ > o_.perclos_high || recent) return DriverState::kDrowsy;
  return distracted ? DriverState::kDistracted : DriverState::kAlert;
}

}  // namespace gazeflow
