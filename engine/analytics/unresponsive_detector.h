// Unresponsive driver: no head or eye movement beyond noise, or the eyes closed with the head
// down, or the face lost just after the head dropped, for unresponsive_s; an escalating event
// (the onset repeats at each further multiple of unresponsive_s, up to `levels`).
#pragma once
#include <cmath>
#include <deque>
#include <vector>

#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"

namespace gazeflow {

class UnresponsiveDetector {
 public:
  struct Options {
    double threshold_s;     // unresponsive_s
    int levels;             // unresponsive_levels
    double still_head_deg, still_eye_deg, smooth_s;
    double lost_drop_deg, lost_drop_s;
  };
  explicit UnresponsiveDetector(const Options& o) : o_(o) {}

  // Feeds the next sample. closed_head_down: the eyes are in a closure episode and the head
  // is at least nod_drop_deg below its baseline at this frame. The event starts where its
  // condition began to hold (for stillness: the first frame of the still window); onsets come
  // at threshold_s and at 2x .. levels x threshold_s of it (same start, value = duration so
  // far); it completes at the first frame where no condition holds, value = duration.
  void add(const GazeSample& s, double period_s, bool closed_head_down,
           std::vector<Event>* completed, std::vector<Event>* onsets);
  void finish(double period_s, std::vector<Event>* completed);

  bool active() const { return active_; }
  // 0 while inactive, else the number of onsets reported for the open event.
  int level() const { return active_ ? level_ : 0; }

 private:
  struct Angles {
    double time_s;
    double v[4];  // head yaw, head pitch, eye yaw, eye pitch; NaN = unknown
  };
  struct Since {
    bool set = false;
    int frame = 0;
    double time_s = 0;
  };
  bool still(const GazeSample& s, double period_s, Since* start);
  bool head_dropped_before_loss() const;

  Options o_;
  std::deque<Angles> raw_;       // the last smooth_s of face frames, for the average
  std::deque<Angles> smoothed_;  // the averaged angles of the last threshold_s of face frames
  std::deque<int> smoothed_frames_;
  std::deque<Angles> pitch_history_;  // the last lost_drop_s of face frames (v[1] = pitch)
  Since closed_down_, lost_;
  bool active_ = false;
  int level_ = 0;
  int start_frame_ = 0, last_frame_ = 0;
  double start_s_ = 0, last_s_ = 0;
};

}  // namespace gazeflow
