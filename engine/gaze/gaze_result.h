// What the gaze stage reports for one frame (the gaze, eye and zone columns of poses.csv).
#pragma once
#include <cmath>
#include <string>

#include "engine/gaze/zones.h"

namespace gazeflow {

enum class GazeSource {
  kNone,  // no gaze (no pose, or no eye measured yet)
  kEyes,  // head pose + pupils measured in this frame (§6.1.4-6.1.5)
  kHeld,  // head pose + the last measured eye direction (eyes closed or occluded, §6.1.2)
  kHead,  // head-only fallback: the head turned too far for the pupils (§6.1.3)
};
const char* gaze_source_name(GazeSource s);  // "", "eyes", "held", "head"

struct GazeResult {
  GazeSource source = GazeSource::kNone;
  GazeRay ray;                                       // right camera frame
  double eye_yaw_deg = NAN, eye_pitch_deg = NAN;     // eye-in-head, from rest (V0)
  double eye_open[2] = {NAN, NAN};                   // subject's right, left; NaN unknown
  // Lid closure (docs/gaze.md "Lid closure"): 0 open .. 1 shut, the lid aperture against
  // this driver's own open aperture learned online; per eye (right, left) and combined
  // (the mean of the eyes measured). NaN where not measured.
  double closure[2] = {NAN, NAN};
  double closure_combined = NAN;
  int zone = -1;                                     // index into the zones; -1 none
  std::string zone_name;
  int pupils = 0;                                    // pupil observations used (eyes x cameras)
  double ocular_radius_mm = NAN;                     // r in use (§6.1.5)
  bool radius_converged = false;
};

}  // namespace gazeflow
