// Pupil centre and spread in an eye patch (§6.1.3): the hat transform and equalisation that
// prepare the patch, and the Gaussian model of its integral projections (eq. 6.3-6.5).
#pragma once
#include <span>

#include <opencv2/core.hpp>

#include "kernels/projections.h"

namespace gazeflow {

// Preprocessed eye patch (§6.1.3): window (clipped to the image) of `gray` after a small
// grey opening (removes most of the corneal glint), the pupil as the mask of the `keep_px`
// darkest pixels (a rank, the thesis' equalisation for illumination invariance), holes
// filled (what is left of a glint on the pupil), the largest blob kept (0 / 255); an empty
// image when no pupil is left (a closed eye).
//
// The thesis applies a hat transform (image minus its closing) before equalising. On eyes
// rendered with a dark lash line the hat transform responds more to the lash line than to
// the pupil inside the darker iris (pupil-centre error 1.6-2.4 px vs 0.9 px on the
// `driving` session, docs/gaze.md), and intensity weights follow the lid's shadow across the
// pupil: the pupil is the darkest structure, so its shape (a binary blob) is what is fitted.
struct EyePatch {
  cv::Mat image;   // CV_8UC1, window-sized
  cv::Rect window; // image coordinates of the patch
};
EyePatch preprocess_eye(const cv::Mat& gray, const cv::Rect& window, int glint_px, double keep_px);

// Gaussian model of one projection (eq. 6.3): mean mu (eq. 6.4) and spread sigma of the
// projection above its floor. Eq. 6.5 prints sum (u - mu) P(u), which is 0 by eq. 6.4; the
// spread is the square root of the second central moment, sum (u - mu)^2 P(u).
struct GaussianFit {
  bool ok = false;
  double mu = 0;     // samples (index units)
  double sigma = 0;  // samples
};
// The floor is min + floor_fraction * (max - min) (0: the projection's minimum).
GaussianFit fit_gaussian(std::span<const float> projection, double floor_fraction = 0.0);

// Vertical centre of a pupil blob a lid cuts (looking down, the lower lid covers its lower
// part; up, the upper lid its top): the free edge plus the radius its widest row gives
// (rows = the row means of a 0/255 blob mask `width` pixels wide). `mu` (the row centroid)
// when the blob is not cut.
double unclip_row_centre(std::span<const float> rows, int width, double mu);

// Pupil from the projections of one preprocessed patch: centre in the projected image's
// pixels plus `offset` (the patch origin in the camera image; column
// means give u, eq. 6.2; row means give v, eq. 6.1) and the spreads in pixels. sigma_v is
// the pupil height the openness is measured with (§6.1.3).
struct PupilFit {
  bool ok = false;
  cv::Point2d centre{0, 0};
  double sigma_u = 0, sigma_v = 0;
};
PupilFit fit_pupil(const ProjectionResult& projections, cv::Point2d offset = {0, 0});

}  // namespace gazeflow
