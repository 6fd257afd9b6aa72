// Pairs the images of two free-running cameras by capture time, not by arrival order
// (docs/live.md): an image is paired with the other camera's image nearest in time within a
// tolerance; an image that can no longer be paired is dropped and counted.
#pragma once
#include <cstdint>
#include <deque>

#include <opencv2/core.hpp>

namespace gazeflow {

class StereoPairer {
 public:
  struct Pair {
    double time_s = 0;  // the earlier of the two capture times
    cv::Mat right, left;
  };
  explicit StereoPairer(double tolerance_s) : tolerance_s_(tolerance_s) {}

  // Adds camera `cam`'s image (0 right, 1 left) captured at `time_s` (one clock for both,
  // ascending per camera). True with *pair when it completes one.
  bool add(int cam, double time_s, cv::Mat image, Pair* pair);
  int64_t unpaired() const { return unpaired_; }

 private:
  struct Shot {
    double t;
    cv::Mat image;
  };
  double tolerance_s_;
  std::deque<Shot> shots_[2];
  int64_t unpaired_ = 0;
};

}  // namespace gazeflow
