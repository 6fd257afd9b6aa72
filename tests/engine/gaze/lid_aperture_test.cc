// Lid aperture on drawn eyes: an open, a half-closed and a shut eye, a light iris, different
// skin above and below a shut lid, a look up that bares the sclera under the iris, windows
// at the image's border, a flat patch, and the options.
#include "engine/gaze/lid_aperture.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace {

// All heights are relative to the eye's head-fixed row `cy` (drawing coordinates: pixel y
// covers [y, y+1)), y down.
struct Eye {
  double cx = 40.3, cy = 34.6;
  double R = 12, pupil_r = 4.5;
  double iris_dx = 0, iris_dy = 0;  // the iris' centre relative to (cx, cy)
  int skin_top = 150, skin_bottom = 150, lash = 40, sclera = 170, iris = 70, pupil = 20;
  int lower_margin = 110;  // a 1 px line at the lower lid's edge (its wet margin)
  double lid_top = -9;     // the upper lid's edge: the lash line's lower side
  double lash_px = 2;      // the lash line's thickness, above lid_top
  double lid_bottom = 9;   // the lower lid's edge
  double noise = 2;        // grey levels, fixed seed
  // The gap between the lids' skin, which the margins bound.
  double gap() const { return lid_bottom - (lid_top - lash_px); }
};

// Drawn at 8x and shrunk (sub-pixel edges), blurred a little (optics) and noised.
cv::Mat draw(const Eye& e, uint64_t seed = 7) {
  const int s = 8, W = 80, H = 72;
  cv::Mat big(H * s, W * s, CV_8UC1, cv::Scalar(e.sclera));
  auto P = [&](double x, double y) { return cv::Point(cvRound(x * s), cvRound(y * s)); };
  auto Y = [&](double rel) { return cvRound((e.cy + rel) * s); };
  const double ix = e.cx + e.iris_dx, iy = e.cy + e.iris_dy;
  cv::circle(big, P(ix, iy), cvRound(e.R * s), cv::Scalar(e.iris), cv::FILLED);
  cv::circle(big, P(ix, iy), cvRound(e.pupil_r * s), cv::Scalar(e.pupil), cv::FILLED);
  cv::rectangle(big, cv::Rect(0, 0, W * s, Y(e.lid_top)), cv::Scalar(e.skin_top), cv::FILLED);
  cv::rectangle(big, cv::Rect(0, Y(e.lid_top - e.lash_px), W * s, Y(e.lid_top) - Y(e.lid_top - e.lash_px)),
                cv::Scalar(e.lash), cv::FILLED);
  cv::rectangle(big, cv::Rect(0, Y(e.lid_bottom), W * s, H * s), cv::Scalar(e.skin_bottom),
                cv::FILLED);
  cv::rectangle(big, cv::Rect(0, Y(e.lid_bottom), W * s, s), cv::Scalar(e.lower_margin),
                cv::FILLED);
  cv::Mat img;
  cv::resize(big, img, {W, H}, 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(img, img, {0, 0}, 0.6);
  cv::Mat noise(img.size(), CV_16S), out;
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, e.noise);
  img.convertTo(out, CV_16S);
  out += noise;
  out.convertTo(img, CV_8U);  // saturates
  return img;
}

// The measurement at the drawn eye (pixel-centre coordinates are 0.5 less than the drawing's).
LidAperture measure(const Eye& e, const LidApertureOptions& o = {}, uint64_t seed = 7) {
  return measure_lid_aperture(draw(e, seed), {e.cx - 0.5, e.cy - 0.5}, e.R, o);
}

TEST(LidAperture, OpenEye) {
  const Eye e;
  const LidAperture a = measure(e);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.aperture_px, e.gap(), 0.15 * e.gap());
  // The margins themselves: the top of the lash line and the lower lid's edge.
  EXPECT_NEAR(a.upper_px, e.lid_top - e.lash_px, 1.0);
  EXPECT_NEAR(a.lower_px, e.lid_bottom, 1.0);
  EXPECT_NEAR(a.aperture_px, a.lower_px - a.upper_px, 1e-9);
  EXPECT_GE(a.contrast, LidApertureOptions().min_step);
}

TEST(LidAperture, OpenEyeOverNoiseSeeds) {
  const Eye e;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const LidAperture a = measure(e, {}, seed);
    ASSERT_TRUE(a.ok) << "seed " << seed;
    EXPECT_NEAR(a.aperture_px, e.gap(), 0.15 * e.gap()) << "seed " << seed;
  }
}

TEST(LidAperture, MarginsFollowSubPixelMoves) {
  Eye e;
  e.noise = 0;
  const LidAperture a = measure(e);
  e.lid_bottom += 0.5;
  e.lid_top -= 0.5;
  const LidAperture b = measure(e);
  ASSERT_TRUE(a.ok);
  ASSERT_TRUE(b.ok);
  EXPECT_NEAR(b.lower_px - a.lower_px, 0.5, 0.25);
  EXPECT_NEAR(b.upper_px - a.upper_px, -0.5, 0.25);
  EXPECT_NEAR(b.aperture_px - a.aperture_px, 1.0, 0.4);
}

TEST(LidAperture, HalfClosedEyeGivesAboutHalf) {
  const Eye open;
  Eye half;
  half.lid_top = 0;  // the upper lid down to the iris' centre, over the pupil's upper half
  const LidAperture a = measure(open), b = measure(half);
  ASSERT_TRUE(a.ok);
  ASSERT_TRUE(b.ok);
  EXPECT_NEAR(b.aperture_px, half.gap(), 0.15 * half.gap());
  const double ratio = b.aperture_px / a.aperture_px;
  EXPECT_GT(ratio, 0.4);
  EXPECT_LT(ratio, 0.7);
}

TEST(LidAperture, ShutEyeIsTheLashBand) {
  Eye e;
  e.lid_top = e.lid_bottom = 5;  // the lids meet at the lash line
  e.lash_px = 2.5;
  const LidAperture a = measure(e);
  ASSERT_TRUE(a.ok);
  EXPECT_LT(a.aperture_px, 0.4 * e.R);
  EXPECT_NEAR(0.5 * (a.upper_px + a.lower_px), e.lid_top - 0.5 * e.lash_px, 1.5);
}

TEST(LidAperture, ShutEyeWithBrighterSkinAboveThanBelow) {
  for (const auto& [above, below] : {std::pair{190, 120}, std::pair{120, 190}}) {
    Eye e;
    e.lid_top = e.lid_bottom = 4;
    e.lash_px = 2.5;
    e.skin_top = above;
    e.skin_bottom = below;
    e.lower_margin = below;
    const LidAperture a = measure(e);
    ASSERT_TRUE(a.ok) << above << "/" << below;
    EXPECT_LT(a.aperture_px, 0.4 * e.R) << above << "/" << below;
  }
}

TEST(LidAperture, LightIrisGivesTheFullApertureNotThePupil) {
  // An iris brighter than the lash line (near infrared), not much darker than the skin: the
  // pupil's step into the iris outdoes the iris' step into the lower lid, so the lower
  // margin is looked for below the fitted pupil's bottom, as the gaze stage passes it.
  Eye e;
  e.iris = 120;
  const double pupil_bottom = e.cy - 0.5 + e.pupil_r;
  EXPECT_LT(measure(e).lower_px, e.lid_bottom - 3);  // without it: the pupil's edge
  const LidAperture a =
      measure_lid_aperture(draw(e), {e.cx - 0.5, e.cy - 0.5}, e.R, {}, pupil_bottom);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.aperture_px, e.gap(), 0.15 * e.gap());
  EXPECT_NEAR(a.upper_px, e.lid_top - e.lash_px, 1.5);
  EXPECT_NEAR(a.lower_px, e.lid_bottom, 1.5);
  EXPECT_GT(a.aperture_px, 2 * e.pupil_r + 3);  // more than the pupil
}

TEST(LidAperture, WindowAtTheImageBorderIsNoResult) {
  const Eye e;
  const cv::Mat img = draw(e);
  EXPECT_TRUE(measure_lid_aperture(img, {e.cx - 0.5, e.cy - 0.5}, e.R).ok);
  EXPECT_FALSE(measure_lid_aperture(img, {3, e.cy - 0.5}, e.R).ok);             // left
  EXPECT_FALSE(measure_lid_aperture(img, {img.cols - 3.0, e.cy - 0.5}, e.R).ok);  // right
  EXPECT_FALSE(measure_lid_aperture(img, {e.cx - 0.5, 10}, e.R).ok);            // top
  EXPECT_FALSE(measure_lid_aperture(img, {e.cx - 0.5, img.rows - 10.0}, e.R).ok);  // bottom
}

TEST(LidAperture, FlatPatchOrBadInputIsNoResult) {
  cv::Mat flat(72, 80, CV_8UC1, cv::Scalar(150));
  cv::Mat noise(flat.size(), CV_16S), f16;
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 1.5);
  flat.convertTo(f16, CV_16S);
  f16 += noise;
  f16.convertTo(flat, CV_8U);
  EXPECT_FALSE(measure_lid_aperture(flat, {40, 36}, 12).ok);
  EXPECT_FALSE(measure_lid_aperture(cv::Mat(), {40, 36}, 12).ok);
  const Eye e;
  EXPECT_FALSE(measure_lid_aperture(draw(e), {e.cx - 0.5, e.cy - 0.5}, 1.0).ok);  // R < 1.5
  EXPECT_FALSE(measure_lid_aperture(draw(e), {e.cx - 0.5, e.cy - 0.5}, NAN).ok);
}

TEST(LidAperture, WindowFollowsHalfWidthAndHalfHeight) {
  const Eye e;
  const cv::Mat img = draw(e);
  // x = 8: the default +-0.5 R (13 columns) fits, +-1 R (25 columns) does not.
  EXPECT_TRUE(measure_lid_aperture(img, {8, e.cy - 0.5}, e.R).ok);
  LidApertureOptions wide;
  wide.half_width = 1.0;
  EXPECT_FALSE(measure_lid_aperture(img, {8, e.cy - 0.5}, e.R, wide).ok);
  // The image cut 20 rows above the eye: the default +-2 R (49 rows) does not fit, +-1.5 R
  // (37 rows) does.
  const cv::Mat cut = img(cv::Rect(0, 14, img.cols, img.rows - 14)).clone();
  const cv::Point2d high(e.cx - 0.5, e.cy - 0.5 - 14);
  EXPECT_FALSE(measure_lid_aperture(cut, high, e.R).ok);
  LidApertureOptions short_window;
  short_window.half_height = 1.5;
  const LidAperture a = measure_lid_aperture(cut, high, e.R, short_window);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.aperture_px, e.gap(), 0.15 * e.gap());
}

TEST(LidAperture, MarginReachBoundsTheSearch) {
  // Within 0.4 R of the pupil only the pupil's own edges are in reach.
  const Eye e;
  LidApertureOptions near;
  near.margin_reach = 0.4;
  near.lower_reach = 0.4;
  const LidAperture a = measure(e, near);
  ASSERT_TRUE(a.ok);
  EXPECT_LT(a.aperture_px, 2 * e.pupil_r + 2);
  EXPECT_GT(measure(e).aperture_px, e.gap() * 0.85);
}

TEST(LidAperture, MinStepRejectsWeakMargins) {
  const Eye e;
  const LidAperture a = measure(e);
  ASSERT_TRUE(a.ok);
  LidApertureOptions strict;
  strict.min_step = a.contrast + 1;
  EXPECT_FALSE(measure(e, strict).ok);
  strict.min_step = a.contrast - 1;
  EXPECT_TRUE(measure(e, strict).ok);
}

// A dark line (a spectacle frame's lower rim, 2 px) `below` px under the eye's centre.
cv::Mat draw_with_rim(const Eye& e, double below) {
  cv::Mat m = draw(e);
  cv::rectangle(m, cv::Rect(0, cvRound(e.cy + below), m.cols, 2), cv::Scalar(5), cv::FILLED);
  return m;
}

TEST(LidAperture, CoreHalfHeightAndMarginReachKeepARimBelowTheLidOut) {
  // The rim 1.2 radii below the eye, darker than the pupil: with the darkest row looked for
  // within +-0.8 R and the margins within 1.2 R of it, the pupil is the inside and the rim
  // is out of reach.
  const Eye e;
  LidApertureOptions o;
  o.core_half_height = 0.8;
  o.margin_reach = 1.2;
  o.lower_reach = 1.2;
  const LidAperture a = measure_lid_aperture(draw_with_rim(e, 14), {e.cx - 0.5, e.cy - 0.5}, e.R, o);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.aperture_px, e.gap(), 0.15 * e.gap());
  EXPECT_NEAR(a.lower_px, e.lid_bottom, 1.0);
}

TEST(LidAperture, SpectacleRimBelowTheLowerLidIsNotTheMargin) {
  // Default options, the rim 0.8 radii under the lower lid (outside the core, inside the
  // margins' reach): the lower margin is still the lid's edge, not the rim's lower side.
  const Eye e;
  const LidAperture a = measure_lid_aperture(draw_with_rim(e, 19), {e.cx - 0.5, e.cy - 0.5}, e.R);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.lower_px, e.lid_bottom, 1.5);
  EXPECT_NEAR(a.aperture_px, e.gap(), 0.15 * e.gap());
}

}  // namespace
}  // namespace gazeflow
