// Sliding PRC (percent road centre, Victor 2005): frames on the road-centre zone over valid
// frames in the trailing window, judged only over a full, sufficiently valid window.
#pragma once
#include <deque>

namespace gazeflow {

class PrcWindow {
 public:
  PrcWindow(double window_s, double min_coverage)
      : window_s_(window_s), min_coverage_(min_coverage) {}

  // Adds the next frame; returns the PRC of the window [time_s + period_s - window_s,
  // time_s + period_s), or NaN while the session is shorter than the window or fewer than
  // min_coverage of the window's frames are valid.
  double add(double time_s, double period_s, bool valid, bool on_centre);

 private:
  struct Frame {
    double time_s;
    bool valid, centre;
  };
  double window_s_, min_coverage_;
  std::deque<Frame> frames_;
  int valid_ = 0, centre_ = 0;
  bool has_first_ = false;
  double first_s_ = 0;
};

}  // namespace gazeflow
