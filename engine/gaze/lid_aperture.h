// The eyelid aperture of one eye in one image: where the upper and lower lid margins cross
// the iris' middle columns, found as the steps from the dark inside to the lid skin, so that
// the aperture shrinks to the lash band when the eye shuts whatever the iris and pupil look
// like (docs/gaze.md
// "Lid closure").
#pragma once
#include <cmath>

#include <opencv2/core.hpp>

namespace gazeflow {

struct LidApertureOptions {
  // The columns averaged into the vertical profile: the iris' middle, +- this many iris
  // radii about the eye's centre (the lids' curve is flat there).
  double half_width = 0.5;
  // The rows searched: +- this many iris radii about the eye's head-fixed position (an open
  // aperture is ~1.6 radii high; the margins move ~1 radius with the eye's pitch).
  double half_height = 2.0;
  // Each margin is looked for within this many radii of the darkest row inside (the pupil
  // of an open eye, the lash band of a shut one): the upper margin sits ~1 radius above the
  // pupil, ~2 when the eye looks up; the lower one moves less (about half the eye's
  // rotation), and a spectacle rim below it must stay out of reach.
  double margin_reach = 2.0;
  double lower_reach = 1.3;
  // The darkest value inside is looked for within +- this many radii of the centre row.
  double core_half_height = 1.3;
  // A margin's step (grey levels per row) below this is no margin: no result.
  double min_step = 2;
  double smooth_sigma_px = 0.8;  // along the profile
  // The lower margin is looked for this far below `lower_from_y`: a blurred step is a few
  // rows wide.
  double edge_clearance_px = 2;
  // With a held lower lid, the dark band ends where the profile is back this share of the
  // way from the darkest row to the lid skin above the upper margin (the skin's brightness
  // within skin_rows radii above it).
  double band_end_fraction = 0.5;
  double skin_rows = 0.5;
  // A dark band at most this many radii high is a shut eye's lash lines (both lids' ~1.5 mm).
  double thin_band = 0.5;
};

struct LidAperture {
  bool ok = false;
  double upper_px = 0, lower_px = 0;  // margin rows relative to the window's centre, y down
  double aperture_px = 0;             // lower_px - upper_px
  double contrast = 0;                // the weaker margin's step, grey levels per row
};

// Measures the aperture in `gray` (CV_8UC1) at column x = `centre.x` (the iris' middle) in
// rows about y = `centre.y` (the eye's head-fixed position), `radius_px` being the expected
// iris radius in this image. `lower_from_y`, where known (not NaN), is an image row the
// lower margin lies below: the bottom of a fitted pupil, whose step into the iris would
// otherwise outdo a light iris' faint step into the lower lid. `lower_held_y`, where known,
// is where the lower lid was seen while the pupil was in full view: with the pupil covered
// the lower margin is that row (under dim light the lower lid is no brighter than the iris
// it borders), unless the dark band below the upper margin is a thin lash band: the lids
// meet there, wherever that is (they rise with eyes rolled up under shut lids).
LidAperture measure_lid_aperture(const cv::Mat& gray, cv::Point2d centre, double radius_px,
                                 const LidApertureOptions& options = {},
                                 double lower_from_y = NAN, double lower_held_y = NAN);

}  // namespace gazeflow
