// Nods: the head pitches down from its eyes-open baseline while the eyes are closed and comes
// back (a drowsy head drop); looking down with the eyes open is not a nod.
#pragma once
#include <cmath>
#include <deque>
#include <vector>

#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"

namespace gazeflow {

class NodDetector {
 public:
  struct Options {
    double drop_deg;      // nod_drop_deg
    double baseline_s;    // nod_baseline_s
    double closed_share;  // nod_closed_share
    double closed_at;     // closure >= this: eyes closed
  };
  explicit NodDetector(const Options& o) : o_(o) {}

  // Feeds the next sample; a completed nod is appended to `completed` at the frame the head
  // is back within half its peak drop (start: the first frame half a nod_drop_deg down;
  // value: the peak drop in degrees). A drop that lasts baseline_s without a closed frame is
  // dropped, so that the baseline follows a new posture.
  void add(const GazeSample& s, double period_s, std::vector<Event>* completed);
  // End of the session: a drop that has not come back is no nod.
  void finish() { in_drop_ = false; }

  // Head pitch minus the baseline at the last sample (NaN without a pose or a baseline).
  double drop_deg() const { return drop_; }
  // The baseline: the median head pitch of the last baseline_s of eyes-open frames, frozen
  // while the head is down; NaN before the first such frame.
  double baseline_deg() const { return baseline_; }

 private:
  struct Pitch {
    double time_s, pitch;
  };
  void update_baseline();

  Options o_;
  std::deque<Pitch> open_pitch_;  // eyes-open frames of the last baseline_s
  double baseline_ = NAN, drop_ = NAN;
  bool in_drop_ = false;
  int start_frame_ = 0;
  double start_s_ = 0, peak_ = 0;
  int down_frames_ = 0, down_closed_ = 0;  // frames at least drop_deg down, closed of them
};

}  // namespace gazeflow
