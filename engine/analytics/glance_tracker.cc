// GlanceTracker: the glance state machine over valid-zone / zone-less / invalid samples.
#include "engine/analytics/glance_tracker.h"

#include "engine/analytics/frame_period.h"

namespace gazeflow {

void GlanceTracker::add(const GazeSample& s, double period_s, std::vector<Glance>* closed) {
  const double t = s.time_s;
  // Missing frames longer than the gap are unknown time, like a long invalid run.
  if (has_prev_ && t - (prev_s_ + period_s) > gap_s_ + kTimeEpsilon) has_transition_ = false;
  has_prev_ = true;
  prev_s_ = t;

  if (s.valid && !s.zone.empty()) {
    in_invalid_ = false;
    if (open_ && open_->zone == s.zone &&
        t - (open_->last_s + period_s) <= gap_s_ + kTimeEpsilon) {
      open_->last_frame = s.frame;  // the gap since the last sample is bridged
      open_->last_s = t;
      has_transition_ = false;
      return;
    }
    if (open_) close(period_s, closed);
    Glance g;
    g.zone = s.zone;
    g.first_frame = has_transition_ ? transition_frame_ : s.frame;
    g.start_s = has_transition_ ? transition_s_ : t;
    g.dwell_frame = g.last_frame = s.frame;
    g.dwell_start_s = g.last_s = t;
    open_ = g;
    has_transition_ = false;
    return;
  }

  if (!s.valid) {
    if (!in_invalid_) in_invalid_ = true, invalid_start_s_ = t;
    if (t + period_s - invalid_start_s_ > gap_s_ + kTimeEpsilon) has_transition_ = false;
  } else {
    in_invalid_ = false;
    if (!has_transition_) has_transition_ = true, transition_frame_ = s.frame, transition_s_ = t;
  }
  // The gap so far (this sample included) lasts t - last_s.
  if (open_ && t - open_->last_s > gap_s_ + kTimeEpsilon) close(period_s, closed);
}

void GlanceTracker::finish(double period_s, std::vector<Glance>* closed) {
  if (open_) close(period_s, closed);
  has_transition_ = false;
}

std::optional<Glance> GlanceTracker::open(double period_s) const {
  if (!open_) return std::nullopt;
  Glance g = *open_;
  g.end_s = g.last_s + period_s;
  return g;
}

void GlanceTracker::close(double period_s, std::vector<Glance>* closed) {
  open_->end_s = open_->last_s + period_s;
  closed->push_back(*open_);
  open_.reset();
}

}  // namespace gazeflow
