// Timestamp pairing of stereo images.
#include "host/live/stereo_pairer.h"

#include <cmath>

namespace gazeflow {

bool StereoPairer::add(int cam, double time_s, cv::Mat image, Pair* pair) {
  shots_[cam].push_back({time_s, std::move(image)});
  while (!shots_[0].empty() && !shots_[1].empty()) {
    Shot& r = shots_[0].front();
    Shot& l = shots_[1].front();
    if (std::abs(r.t - l.t) <= tolerance_s_) {
      // The nearest match may be the other camera's next image: wait for it while it could be.
      const int later = r.t > l.t ? 0 : 1;
      const std::deque<Shot>& other = shots_[1 - later];
      if (other.size() > 1 &&
          std::abs(other[1].t - shots_[later].front().t) < std::abs(r.t - l.t)) {
        shots_[1 - later].pop_front();
        ++unpaired_;
        continue;
      }
      pair->time_s = std::min(r.t, l.t);
      pair->right = std::move(r.image);
      pair->left = std::move(l.image);
      shots_[0].pop_front();
      shots_[1].pop_front();
      return true;
    }
    // The older image is too old for the other camera's oldest, hence for all its later ones.
    shots_[r.t < l.t ? 0 : 1].pop_front();
    ++unpaired_;
  }
  return false;
}

}  // namespace gazeflow
