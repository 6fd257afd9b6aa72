// PrcWindow: counts of valid and road-centre frames in the trailing window.
#include "engine/analytics/prc_window.h"

#include <algorithm>
#include <cmath>

#include "engine/analytics/frame_period.h"

namespace gazeflow {

double PrcWindow::add(double time_s, double period_s, bool valid, bool on_centre) {
  if (!has_first_) has_first_ = true, first_s_ = time_s;
  frames_.push_back({time_s, valid, on_centre});
  valid_ += valid, centre_ += on_centre;
  // Half a period of slack: frame times jitter, window edges fall between frames.
  const double slack = std::max(kTimeEpsilon, 0.5 * period_s);
  const double from = time_s + period_s - window_s_;
  while (frames_.front().time_s < from - slack) {
    valid_ -= frames_.front().valid, centre_ -= frames_.front().centre;
    frames_.pop_front();
  }
  const bool full = time_s + period_s - first_s_ >= window_s_ - slack;
  if (!full || valid_ == 0 || valid_ < min_coverage_ * static_cast<double>(frames_.size()) - 1e-9)
    return NAN;
  return static_cast<double>(centre_) / valid_;
}

}  // namespace gazeflow
