// FramePeriod: running lower median of the recent frame time differences.
#include "engine/analytics/frame_period.h"

#include <algorithm>
#include <vector>

namespace gazeflow {

void FramePeriod::add(double time_s) {
  if (has_last_ && time_s > last_s_) {
    diffs_.push_back(time_s - last_s_);
    if (static_cast<int>(diffs_.size()) > kHistory) diffs_.pop_front();
    std::vector<double> d(diffs_.begin(), diffs_.end());
    const auto mid = d.begin() + (d.size() - 1) / 2;
    std::nth_element(d.begin(), mid, d.end());
    period_s_ = *mid;
  }
  has_last_ = true;
  last_s_ = time_s;
}

}  // namespace gazeflow
