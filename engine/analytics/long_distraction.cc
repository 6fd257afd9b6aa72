// LongDistraction: the chain of consecutive off-road glances.
#include "engine/analytics/long_distraction.h"

#include "engine/analytics/frame_period.h"

namespace gazeflow {

void LongDistraction::off_road(const Glance& g, double period_s, std::vector<Event>* completed,
                               std::vector<Event>* onsets) {
  const bool same = active_ && g.first_frame == glance_frame_;
  const bool follows = active_ && g.start_s - end_s(period_s) <= gap_s_ + kTimeEpsilon;
  if (!same && !follows) {
    road(period_s, completed);
    active_ = true, onset_fired_ = false;
    first_frame_ = g.first_frame, start_s_ = g.start_s;
  }
  glance_frame_ = g.first_frame;
  last_frame_ = g.last_frame, last_s_ = g.last_s;
  const double d = end_s(period_s) - start_s_;
  if (!onset_fired_ && reaches(d, threshold_s_)) {
    onset_fired_ = true;
    onsets->push_back({first_frame_, start_s_, -1, NAN, event_kind::kLongDistraction, "", d});
  }
}

void LongDistraction::road(double period_s, std::vector<Event>* completed) {
  if (!active_) return;
  active_ = false;
  const double d = end_s(period_s) - start_s_;
  if (reaches(d, threshold_s_))
    completed->push_back({first_frame_, start_s_, last_frame_, end_s(period_s),
                          event_kind::kLongDistraction, "", d});
}

void LongDistraction::idle(double next_start_s, double period_s, std::vector<Event>* completed) {
  if (active_ && next_start_s - end_s(period_s) > gap_s_ + kTimeEpsilon) road(period_s, completed);
}

}  // namespace gazeflow
