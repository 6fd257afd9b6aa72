// Options of the gaze stage (chapter 6): eye location at model creation, eye tracking, pupil
// fit, openness, the head-only fallback, the ocular radius and the fixation zones.
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/gaze/iris_fit.h"
#include "engine/gaze/lid_aperture.h"
#include "engine/gaze/lid_closure.h"
#include "engine/gaze/ocular_calibration.h"
#include "engine/gaze/zones.h"

namespace gazeflow {

struct GazeOptions {
  bool enabled = true;
  // §6.1.1: OpenCV's eye cascade (opencv-data) inside the upper face; where it finds no eye
  // on a side, the darkest region of that side is taken.
  std::string eye_cascade = "/usr/share/opencv4/haarcascades/haarcascade_eye.xml";
  // §6.1.2: the two smaller sizes of the multisize kernel; below this mean correlation an
  // eye is closed or occluded.
  std::vector<int> eye_sizes{21, 41};
  float eye_threshold = 0.5f;
  // Eye windows, as fractions of the eye aperture (corner to corner) in pixels: the pupil
  // fit window (about an iris wide, so that the corners and most of the lids stay out), the
  // pixels kept as pupil (a fraction of the window at its nominal size: a pupil of ~5 mm in
  // a 28 mm aperture), the glint the opening removes, and the farthest a tracked pupil may
  // sit from its model projection before it is a pose outlier.
  double window_width = 0.4, window_height = 0.35;
  double pupil_fraction = 0.15;
  double glint = 0.05;
  double max_pupil_offset = 0.6;
  int pupil_passes = 2;  // fit, re-centre the window on the fit, fit again
  // The iris (docs/gaze.md "The iris"): its limbus fitted around the pupil's centre gives the
  // eye's centre wherever it is found, and shows the eye open when the lids cover the pupil.
  // The expected radius is the adult mean (a visible iris diameter of about 11.8 mm, with
  // little spread between people); the fit accepts radius_tolerance around it.
  bool use_iris = true;
  double iris_radius_mm = 5.9;
  int iris_passes = 2;  // fit, fit again from the fitted centre
  // Pupil and iris centres within this many iris radii of each other agree.
  double iris_agreement = 0.25;
  // The openness reported for an eye whose limbus is seen but whose pupil is lid-cut: above
  // closed_fraction (the eye is open) and below a round pupil's 1.
  double iris_open = 0.6;
  IrisFitOptions iris;
  // Lid closure (docs/gaze.md "Lid closure"): the lid aperture measured in every image that
  // sees an eye, and the closure against this driver's learned open and shut apertures.
  bool measure_lids = true;
  LidApertureOptions lids;
  // The lower lid moves little: its margin is measured below the pupil where the pupil is
  // round (in full view); once this many such frames are seen, where it is not round (a lid
  // over it, a shut eye), it is held at the median of those (LidApertureOptions).
  int lower_lid_min_samples = 15;
  LidClosureOptions closure;
  // §6.1.3: at or below this openness (current / initial pupil height) the eye direction is
  // not measured and the last one is kept.
  double closed_fraction = 0.5;
  // A camera sees an eye only while its view is within this angle of the eye's rest
  // direction (beyond it the nose and the orbit hide the pupil).
  double max_view_angle_deg = 60;
  // A pupil measured further than this from rest is a wrong fit (the eyes turn < ~45 deg
  // in their orbits); of several pupils, one further than consistency_deg from their median
  // direction is dropped.
  double max_eye_angle_deg = 50;
  double consistency_deg = 8;
  // §6.1.3 head-only fallback: no pupil measured and the head turned at least this far in
  // yaw: the gaze is the head direction, and the zone the one nearest to it within
  // head_zone_max_deg (a turned head means a mirror on that side).
  double head_only_yaw_deg = 35;
  // §6.1.2 keeps the last eye direction while both eyes fail; for a blink's length. Longer
  // (a hand over the eyes, pupils under the lids) the eyes have moved on, and the head
  // direction is the better guess.
  double max_hold_s = 0.5;
  double head_zone_max_deg = 30;
  OcularCalibrationOptions ocular;  // §6.1.5
  // Fixation zones (zones.yml; the host fills in the default cabin when a session has none).
  std::vector<Zone> zones;
  Status Check() const;
};

}  // namespace gazeflow
