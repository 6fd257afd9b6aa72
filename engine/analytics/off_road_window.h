// Cumulative eyes-off-road time in a trailing window (visual time sharing): the off-road
// glances' time inside the window that ends with the current frame.
#pragma once
#include <deque>

#include "engine/analytics/glance_tracker.h"

namespace gazeflow {

class OffRoadWindow {
 public:
  explicit OffRoadWindow(double window_s) : window_s_(window_s) {}

  // An off-road glance started or grew (the same glance again: same first frame). Glances come
  // in time order; the time of a transition counts once its glance is known.
  void update(const Glance& g);
  // Off-road seconds within [time_s + period_s - window_s, time_s + period_s).
  double seconds(double time_s, double period_s);

 private:
  struct Extent {
    int first_frame;
    double start_s, last_s;
  };
  double window_s_;
  std::deque<Extent> extents_;
};

}  // namespace gazeflow
