// Iris (limbus) fit on drawn eyes: an open eye, a pupil half under the upper lid, a glint on
// the iris, an iris brighter than the sclera, spectacle-frame and lash lines, and a closed eye.
#include "engine/gaze/iris_fit.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace {

struct Drawing {
  cv::Point2d iris{40.3, 27.6};
  double iris_r = 11, pupil_r = 4.5;
  int sclera = 200, iris_grey = 90, limbus = 60, pupil = 20, skin = 150;
  double lid_top = 16, lid_bottom = 38;  // skin above / below
  cv::Point2d glint{-100, -100};         // relative to the iris centre; off-image = none
  double frame_line_y = -1;               // a dark horizontal line (a spectacle frame) at y
};

// Drawn at 8x and shrunk (sub-pixel edges). The limbus is a darker ring 1.2 px wide.
cv::Mat draw(const Drawing& d) {
  const int s = 8, W = 80, H = 56;
  cv::Mat big(H * s, W * s, CV_8UC1, cv::Scalar(d.sclera));
  auto P = [&](cv::Point2d p) { return cv::Point(cvRound(p.x * s), cvRound(p.y * s)); };
  cv::circle(big, P(d.iris), cvRound(d.iris_r * s), cv::Scalar(d.limbus), cv::FILLED);
  cv::circle(big, P(d.iris), cvRound((d.iris_r - 1.2) * s), cv::Scalar(d.iris_grey), cv::FILLED);
  cv::circle(big, P(d.iris), cvRound(d.pupil_r * s), cv::Scalar(d.pupil), cv::FILLED);
  cv::circle(big, P(d.iris + d.glint), 2 * s, cv::Scalar(245), cv::FILLED);
  cv::rectangle(big, cv::Rect(0, 0, W * s, cvRound(d.lid_top * s)), cv::Scalar(d.skin), cv::FILLED);
  cv::rectangle(big, cv::Rect(0, cvRound(d.lid_top * s) - 2 * s, W * s, 2 * s), cv::Scalar(40),
                cv::FILLED);  // the lash line at the lid's edge
  cv::rectangle(big, cv::Rect(0, cvRound(d.lid_bottom * s), W * s, H * s), cv::Scalar(d.skin),
                cv::FILLED);
  if (d.frame_line_y > 0)
    cv::line(big, P({0, d.frame_line_y}), P({80, d.frame_line_y + 6}), cv::Scalar(15), 2 * s);
  cv::Mat img;
  cv::resize(big, img, {W, H}, 0, 0, cv::INTER_AREA);
  return img;
}

// The drawing's pixel x covers [x, x+1): the fit's pixel-centre coordinates are 0.5 less.
void expect_centre(const IrisFit& f, const Drawing& d, double tol) {
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.centre.x, d.iris.x - 0.5, tol);
  EXPECT_NEAR(f.centre.y, d.iris.y - 0.5, tol);
  EXPECT_NEAR(f.radius_px, d.iris_r, 1.0);
}

TEST(IrisFit, OpenEyeFromAFarGuess) {
  const Drawing d;
  const IrisFit f = fit_iris(draw(d), d.iris + cv::Point2d(3, -2), 11);
  expect_centre(f, d, 0.3);
  EXPECT_GE(f.inliers, 10);
}

TEST(IrisFit, PupilHalfUnderTheUpperLid) {
  // A look down: the upper lid comes down over half the pupil; only the limbus' sides and
  // the lower half of the pupil are left.
  Drawing d;
  d.lid_top = d.iris.y;
  d.lid_bottom = d.iris.y + 9;
  const IrisFit f = fit_iris(draw(d), d.iris + cv::Point2d(0, 2), 11);
  expect_centre(f, d, 0.5);
}

TEST(IrisFit, GlintOnTheIrisAndASpectacleFrame) {
  Drawing d;
  d.glint = {6, -3};
  d.frame_line_y = 41;
  const IrisFit f = fit_iris(draw(d), d.iris + cv::Point2d(-2, 1), 11);
  expect_centre(f, d, 0.4);
}

TEST(IrisFit, IrisBrighterThanTheSclera) {
  // Near infrared can make an iris reflect more than the shadowed sclera beside it.
  Drawing d;
  d.sclera = 120;
  d.iris_grey = 170;
  d.limbus = 150;
  const IrisFit f = fit_iris(draw(d), d.iris + cv::Point2d(2, 2), 11);
  expect_centre(f, d, 0.4);
}

TEST(IrisFit, NoIrisBehindClosedLids) {
  Drawing d;
  d.lid_top = 100;  // skin everywhere
  EXPECT_FALSE(fit_iris(draw(d), d.iris, 11).ok);
}

TEST(IrisFit, RadiusFarFromTheExpectedOneIsRejected) {
  const Drawing d;
  EXPECT_FALSE(fit_iris(draw(d), d.iris, 22).ok);  // expected twice the drawn size
}

}  // namespace
}  // namespace gazeflow
