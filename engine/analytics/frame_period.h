// The frame period of a sample stream, in which all durations are measured: a run of frames
// from a to b lasts time(b) - time(a) + one period (frames x period at a constant rate).
#pragma once
#include <deque>

namespace gazeflow {

// Sample times are compared with this slack so that i/30.0-style times hit thresholds exactly.
inline constexpr double kTimeEpsilon = 1e-6;
inline bool reaches(double duration_s, double threshold_s) {
  return duration_s >= threshold_s - kTimeEpsilon;
}

class FramePeriod {
 public:
  // Times must increase; non-positive differences are ignored.
  void add(double time_s);
  // The lower median of the last kHistory positive differences (a dropped frame doubles one
  // difference, it must not stretch every duration); 0 until two samples were seen.
  double period_s() const { return period_s_; }

 private:
  static constexpr int kHistory = 15;
  std::deque<double> diffs_;
  bool has_last_ = false;
  double last_s_ = 0;
  double period_s_ = 0;
};

}  // namespace gazeflow
