// IntervalEvent: start, extreme value and end of a condition's run of frames.
#include "engine/analytics/interval_event.h"

#include <algorithm>

namespace gazeflow {

void IntervalEvent::update(const GazeSample& s, double period_s, bool holds, double value,
                           std::vector<Event>* completed, std::vector<Event>* onsets) {
  if (!holds) {
    finish(period_s, completed);
    return;
  }
  if (!active_) {
    active_ = true;
    event_ = {s.frame, s.time_s, -1, NAN, kind_, "", value};
    onsets->push_back(event_);
  }
  event_.value = keep_max_ ? std::max(event_.value, value) : std::min(event_.value, value);
  last_frame_ = s.frame, last_s_ = s.time_s;
}

void IntervalEvent::finish(double period_s, std::vector<Event>* completed) {
  if (!active_) return;
  active_ = false;
  Event e = event_;
  e.end_frame = last_frame_;
  e.end_s = last_s_ + period_s;
  completed->push_back(e);
}

}  // namespace gazeflow
