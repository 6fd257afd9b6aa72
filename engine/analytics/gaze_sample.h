// One video frame's input to the distraction analytics: the fixation zone and eye openness.
#pragma once
#include <cmath>
#include <string>

namespace gazeflow {

struct GazeSample {
  int frame = 0;          // video frame index (reported in events)
  double time_s = 0;      // frame time; strictly increasing from sample to sample
  bool valid = false;     // a gaze/zone estimate exists (tracking succeeded)
  std::string zone;       // fixation zone, "" = none of the zones (only meaningful if valid)
  double eye_open = NAN;  // 0..1 mean openness of the eyes, NaN = unknown (counts as open)
};

}  // namespace gazeflow
