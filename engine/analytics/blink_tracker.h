// Eye closures from eye_open: every run of closed samples is a blink; one that lasts
// eyes_closed_s is also an eyes_closed event (a drowsiness cue), with an onset when it gets there.
#pragma once
#include <vector>

#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"

namespace gazeflow {

class BlinkTracker {
 public:
  BlinkTracker(double closed_below, double eyes_closed_s)
      : closed_below_(closed_below), eyes_closed_s_(eyes_closed_s) {}

  // eye_open < closed_below is closed; NaN (unknown) is open, so it ends a run.
  void add(const GazeSample& s, double period_s, std::vector<Event>* completed,
           std::vector<Event>* onsets);
  void finish(double period_s, std::vector<Event>* completed);

  // Closed runs and their total seconds so far, the open run included.
  int blinks() const { return blinks_ + (in_run_ ? 1 : 0); }
  double closed_s(double period_s) const;

 private:
  double run_s(double period_s) const { return last_s_ + period_s - start_s_; }
  void close(double period_s, std::vector<Event>* completed);

  double closed_below_, eyes_closed_s_;
  int blinks_ = 0;
  double closed_total_s_ = 0;  // completed runs
  bool in_run_ = false, onset_fired_ = false;
  int start_frame_ = 0, last_frame_ = 0;
  double start_s_ = 0, last_s_ = 0;
};

}  // namespace gazeflow
