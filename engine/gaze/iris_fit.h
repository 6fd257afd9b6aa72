// The iris centre from its limbus (the iris' outer edge): edge points found along rays cast
// from a first guess, kept where the image gradient is radial, and a circle fitted to them
// robustly (every triple of points tried, bounded). The limbus is an iris wide where the
// pupil is a third of that, and its two side arcs stay visible when the lids cover the top
// and bottom of the iris and the pupil itself: a look down, a heavy lid or a glint on the
// pupil still give a centre (docs/gaze.md "The iris").
#pragma once
#include <opencv2/core.hpp>

namespace gazeflow {

struct IrisFitOptions {
  // Edge search along each ray, in expected iris radii from the guess: inside the lower
  // bound lie the pupil's edge and the glints, outside the upper one the eye corners.
  double min_radius = 0.55, max_radius = 1.5;
  // Rays every `ray_step_deg`, only within `side_span_deg` of horizontal on each side: above
  // and below, the lids cross the limbus.
  double ray_step_deg = 8;
  double side_span_deg = 56;
  // An edge point's gradient must point along its ray (cosine at least this): the limbus
  // is a circle about the centre, a lid margin or a lash line is not.
  double min_alignment = 0.9;
  // An edge weaker than this share of the strongest of the eye is noise.
  double min_strength = 0.25;
  // A circle's support: points within inlier_px of it; its radius within this factor of the
  // expected one; at least min_inliers of them, min_side_inliers on each side (left, right).
  double inlier_px = 0.75;
  double radius_tolerance = 0.3;
  int min_inliers = 6;
  int min_side_inliers = 2;
  // Smoothing of the eye region before the gradient (pixels).
  double smooth_sigma_px = 0.8;
};

struct IrisFit {
  bool ok = false;
  cv::Point2d centre{0, 0};
  double radius_px = 0;
  int inliers = 0;
  int edges = 0;          // edge points found (rays with an edge)
  double rms_px = 0;      // inliers' distance to the circle
};

// Fits the iris of `gray` (CV_8UC1) near `guess` whose radius is about `radius_px`.
IrisFit fit_iris(const cv::Mat& gray, cv::Point2d guess, double radius_px,
                 const IrisFitOptions& options = {});
// fit_iris, then again from each fitted centre, `passes` fits in all (the rays of a guess
// off the centre meet the limbus obliquely); the last fit that succeeded.
IrisFit fit_iris_refined(const cv::Mat& gray, cv::Point2d guess, double radius_px, int passes,
                         const IrisFitOptions& options = {});

}  // namespace gazeflow
