// An event that lasts while a per-frame condition holds (visual time sharing, PRC low/high):
// onset at the first frame where it holds, completed at the first frame where it stops.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"

namespace gazeflow {

class IntervalEvent {
 public:
  // The event's value is the largest (keep_max) or smallest value seen while it held.
  IntervalEvent(std::string kind, bool keep_max) : kind_(std::move(kind)), keep_max_(keep_max) {}

  // The condition and its value at sample s.
  void update(const GazeSample& s, double period_s, bool holds, double value,
              std::vector<Event>* completed, std::vector<Event>* onsets);
  // End of the session: an event still holding ends at its last frame.
  void finish(double period_s, std::vector<Event>* completed);

 private:
  std::string kind_;
  bool keep_max_;
  bool active_ = false;
  Event event_;             // the open event: start, extreme value so far
  int last_frame_ = 0;      // last frame where the condition held
  double last_s_ = 0;
};

}  // namespace gazeflow
