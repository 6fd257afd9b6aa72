// BlinkTracker: runs of closed-eye samples.
#include "engine/analytics/blink_tracker.h"

#include "engine/analytics/frame_period.h"

namespace gazeflow {

void BlinkTracker::add(const GazeSample& s, double period_s, std::vector<Event>* completed,
                       std::vector<Event>* onsets) {
  if (!(s.eye_open < closed_below_)) {
    if (in_run_) close(period_s, completed);
    return;
  }
  if (!in_run_) {
    in_run_ = true, onset_fired_ = false;
    start_frame_ = s.frame, start_s_ = s.time_s;
  }
  last_frame_ = s.frame, last_s_ = s.time_s;
  if (!onset_fired_ && reaches(run_s(period_s), eyes_closed_s_)) {
    onset_fired_ = true;
    onsets->push_back(
        {start_frame_, start_s_, -1, NAN, event_kind::kEyesClosed, "", run_s(period_s)});
  }
}

void BlinkTracker::finish(double period_s, std::vector<Event>* completed) {
  if (in_run_) close(period_s, completed);
}

double BlinkTracker::closed_s(double period_s) const {
  return closed_total_s_ + (in_run_ ? run_s(period_s) : 0);
}

void BlinkTracker::close(double period_s, std::vector<Event>* completed) {
  const double d = run_s(period_s);
  const double end_s = last_s_ + period_s;
  completed->push_back({start_frame_, start_s_, last_frame_, end_s, event_kind::kBlink, "", d});
  if (reaches(d, eyes_closed_s_))
    completed->push_back(
        {start_frame_, start_s_, last_frame_, end_s, event_kind::kEyesClosed, "", d});
  ++blinks_;
  closed_total_s_ += d;
  in_run_ = false;
}

}  // namespace gazeflow
