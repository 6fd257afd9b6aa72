// UnresponsiveDetector: the stillness window, the closed-and-down and face-lost timers, and the
// escalating event over them.
#include "engine/analytics/unresponsive_detector.h"

#include <algorithm>

#include "engine/analytics/frame_period.h"

namespace gazeflow {

void UnresponsiveDetector::add(const GazeSample& s, double period_s, bool closed_head_down,
                               std::vector<Event>* completed, std::vector<Event>* onsets) {
  const double end_s = s.time_s + period_s;
  // (a) stillness over the trailing window.
  Since still_start;
  const bool is_still = still(s, period_s, &still_start);
  // (b) eyes closed with the head down.
  if (!closed_head_down) closed_down_ = {};
  else if (!closed_down_.set) closed_down_ = {true, s.frame, s.time_s};
  // (c) the face lost just after the head dropped.
  if (s.face) {
    lost_ = {};
  } else if (!lost_.set && !pitch_history_.empty()) {
    if (head_dropped_before_loss()) lost_ = {true, s.frame, s.time_s};
    pitch_history_.clear();  // judged once per loss
  }
  if (s.face && !std::isnan(s.head_pitch_deg)) {
    pitch_history_.push_back({s.time_s, {NAN, s.head_pitch_deg, NAN, NAN}});
    while (pitch_history_.front().time_s < s.time_s - o_.lost_drop_s - kTimeEpsilon)
      pitch_history_.pop_front();
  }

  // The earliest start among the conditions that have held long enough.
  Since start = is_still ? still_start : Since{};
  for (const Since* c : {&closed_down_, &lost_})
    if (c->set && reaches(end_s - c->time_s, o_.threshold_s) &&
        (!start.set || c->time_s < start.time_s))
      start = *c;
  if (!start.set) {
    finish(period_s, completed);
    return;
  }
  if (!active_) {
    active_ = true, level_ = 0;
    start_frame_ = start.frame, start_s_ = start.time_s;
  }
  last_frame_ = s.frame, last_s_ = s.time_s;
  const double d = end_s - start_s_;
  while (level_ < o_.levels && reaches(d, (level_ + 1) * o_.threshold_s)) {
    ++level_;
    onsets->push_back({start_frame_, start_s_, -1, NAN, event_kind::kUnresponsive, "", d});
  }
}

void UnresponsiveDetector::finish(double period_s, std::vector<Event>* completed) {
  if (!active_) return;
  active_ = false;
  const double end_s = last_s_ + period_s;
  completed->push_back(
      {start_frame_, start_s_, last_frame_, end_s, event_kind::kUnresponsive, "", end_s - start_s_});
}

bool UnresponsiveDetector::still(const GazeSample& s, double period_s, Since* start) {
  const Angles a{s.time_s, {s.head_yaw_deg, s.head_pitch_deg, s.eye_yaw_deg, s.eye_pitch_deg}};
  if (!s.face || std::isnan(a.v[0]) || std::isnan(a.v[1])) {
    raw_.clear(), smoothed_.clear(), smoothed_frames_.clear();  // stillness needs the head
    return false;
  }
  // The trailing average over smooth_s takes the frame-to-frame noise out.
  raw_.push_back(a);
  while (raw_.size() > 1 && raw_.front().time_s < s.time_s + period_s - o_.smooth_s - 0.5 * period_s)
    raw_.pop_front();
  Angles m{s.time_s, {NAN, NAN, NAN, NAN}};
  for (int k = 0; k < 4; ++k) {
    double sum = 0;
    int n = 0;
    for (const Angles& r : raw_)
      if (!std::isnan(r.v[k])) sum += r.v[k], ++n;
    if (n > 0) m.v[k] = sum / n;
  }
  smoothed_.push_back(m);
  smoothed_frames_.push_back(s.frame);
  // The window [t + p - threshold_s, t + p), with half a period of slack as in PrcWindow.
  const double slack = std::max(kTimeEpsilon, 0.5 * period_s);
  const double from = s.time_s + period_s - o_.threshold_s;
  while (smoothed_.size() > 1 && smoothed_.front().time_s < from - slack)
    smoothed_.pop_front(), smoothed_frames_.pop_front();
  if (smoothed_.front().time_s > from + slack) return false;  // shorter than the window
  for (int k = 0; k < 4; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (const Angles& w : smoothed_)
      if (!std::isnan(w.v[k])) lo = std::min(lo, w.v[k]), hi = std::max(hi, w.v[k]);
    // Unknown eye angles (closed lids) do not count as movement.
    if (hi - lo > (k < 2 ? o_.still_head_deg : o_.still_eye_deg)) return false;
  }
  *start = {true, smoothed_frames_.front(), smoothed_.front().time_s};
  return true;
}

bool UnresponsiveDetector::head_dropped_before_loss() const {
  double lowest = INFINITY;
  for (const Angles& p : pitch_history_) lowest = std::min(lowest, p.v[1]);
  return pitch_history_.back().v[1] - lowest >= o_.lost_drop_deg;
}

}  // namespace gazeflow
