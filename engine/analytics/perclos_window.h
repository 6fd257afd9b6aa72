// Sliding PERCLOS (Wierwille et al. 1994; Dinges & Grace 1998): the share of the trailing
// window's frames with the lids at least 80 % (P80) or 70 % (P70) closed, and the mean
// closure (EM), judged only over a full, sufficiently known window.
#pragma once
#include <cmath>
#include <deque>

namespace gazeflow {

class PerclosWindow {
 public:
  PerclosWindow(double window_s, double min_coverage);
  struct Value {
    double p80 = NAN, p70 = NAN, em = NAN;  // NaN until judged
  };
  // Adds the next frame (closure NaN = unknown, not counted); returns the trailing window
  // [time_s + period_s - window_s, time_s + period_s): p80 = share of known frames with
  // closure >= 0.8, p70 = share >= 0.7, em = mean closure; judged (non-NaN) only once the
  // session spans window_s and at least min_coverage of the window's frames are known.
  Value add(double time_s, double period_s, double closure);

 private:
  struct Frame {
    double time_s;
    bool known, p80, p70;
    double closure;  // 0 when unknown
  };
  double window_s_, min_coverage_;
  std::deque<Frame> frames_;
  int known_ = 0, p80_ = 0, p70_ = 0;
  double sum_ = 0;  // sum of the known closures in the window
  bool has_first_ = false;
  double first_s_ = 0;
};

}  // namespace gazeflow
