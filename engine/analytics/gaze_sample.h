// One video frame's input to the distraction and fatigue analytics: the fixation zone, eye
// openness and lid closure, and the head and eye angles.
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
  // Fatigue inputs (docs/analytics.md "Fatigue").
  bool face = false;      // a head pose exists for the frame (the face is tracked)
  double closure = NAN;   // 0 open .. 1 shut, mean over the eyes measured; NaN = unknown
  // Head pose (yaw, pitch; pitch > 0 is the head down), NaN without a pose.
  double head_yaw_deg = NAN, head_pitch_deg = NAN;
  // Eye-in-head direction (pitch > 0 is a look down), NaN without a gaze from the eyes.
  double eye_yaw_deg = NAN, eye_pitch_deg = NAN;
};

}  // namespace gazeflow
