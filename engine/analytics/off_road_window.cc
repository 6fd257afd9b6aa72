// OffRoadWindow: overlap of the off-road glance extents with the trailing window.
#include "engine/analytics/off_road_window.h"

#include <algorithm>

namespace gazeflow {

void OffRoadWindow::update(const Glance& g) {
  if (!extents_.empty() && extents_.back().first_frame == g.first_frame)
    extents_.back().last_s = g.last_s;
  else
    extents_.push_back({g.first_frame, g.start_s, g.last_s});
}

double OffRoadWindow::seconds(double time_s, double period_s) {
  const double to = time_s + period_s, from = to - window_s_;
  while (!extents_.empty() && extents_.front().last_s + period_s <= from) extents_.pop_front();
  double sum = 0;
  for (const Extent& e : extents_)
    sum += std::max(0.0, std::min(e.last_s + period_s, to) - std::max(e.start_s, from));
  return sum;
}

}  // namespace gazeflow
