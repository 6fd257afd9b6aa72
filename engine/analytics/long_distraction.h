// Long distraction: continuous eyes off road over consecutive off-road glances (the zone may
// change), ended by a road glance or by unknown time (no glance) longer than the glance gap.
#pragma once
#include <vector>

#include "engine/analytics/event.h"
#include "engine/analytics/glance_tracker.h"

namespace gazeflow {

class LongDistraction {
 public:
  LongDistraction(double glance_gap_s, double threshold_s)
      : gap_s_(glance_gap_s), threshold_s_(threshold_s) {}

  // An off-road glance started or grew (the same glance again: same first frame).
  void off_road(const Glance& g, double period_s, std::vector<Event>* completed,
                std::vector<Event>* onsets);
  // A road glance is in progress: the chain is over.
  void road(double period_s, std::vector<Event>* completed);
  // No glance is open: ends the chain once the next glance cannot start (at next_start_s or
  // later) within the gap after it, so the event completes without waiting for that glance.
  void idle(double next_start_s, double period_s, std::vector<Event>* completed);
  void finish(double period_s, std::vector<Event>* completed) { road(period_s, completed); }
  // A chain is open and has reached the threshold (its onset was reported).
  bool reported() const { return active_ && onset_fired_; }

 private:
  double end_s(double period_s) const { return last_s_ + period_s; }

  double gap_s_, threshold_s_;
  bool active_ = false, onset_fired_ = false;
  int first_frame_ = 0, last_frame_ = 0;
  int glance_frame_ = 0;  // first frame of the chain's latest glance
  double start_s_ = 0, last_s_ = 0;
};

}  // namespace gazeflow
