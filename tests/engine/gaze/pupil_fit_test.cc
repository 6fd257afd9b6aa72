// Pupil fit (§6.1.3) on drawn eyes: centre of a pupil with a glint, a lid-cut pupil, and the
// Gaussian moments of a projection.
#include "engine/gaze/pupil_fit.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace {

// An eye drawn at 8x and shrunk (sub-pixel edges): skin 150, sclera 200, iris 90 (r 12 px),
// pupil 20 (r 5 px) at `pupil`, a glint 240 (r 2 px) at pupil + glint_offset, the lids as
// skin above y = lid_top and below y = lid_bottom.
cv::Mat draw_eye(cv::Point2d pupil, cv::Point2d glint_offset, double lid_top, double lid_bottom) {
  const int s = 8, W = 80, H = 50;
  cv::Mat big(H * s, W * s, CV_8UC1, cv::Scalar(200));
  auto P = [&](cv::Point2d p) { return cv::Point(cvRound(p.x * s), cvRound(p.y * s)); };
  cv::circle(big, P(pupil), 12 * s, cv::Scalar(90), cv::FILLED);
  cv::circle(big, P(pupil), 5 * s, cv::Scalar(20), cv::FILLED);
  cv::circle(big, P(pupil + glint_offset), 2 * s, cv::Scalar(240), cv::FILLED);
  cv::rectangle(big, cv::Rect(0, 0, W * s, cvRound(lid_top * s)), cv::Scalar(150), cv::FILLED);
  cv::rectangle(big, cv::Rect(0, cvRound(lid_bottom * s), W * s, H * s), cv::Scalar(150),
                cv::FILLED);
  cv::Mat img;
  cv::resize(big, img, {W, H}, 0, 0, cv::INTER_AREA);
  return img;
}

PupilFit fit(const cv::Mat& img, cv::Point2d start, int passes = 3) {
  auto kernel = make_projection_kernel_cpu();
  const double ap = 58;  // aperture, px
  PupilFit f;
  for (int p = 0; p < passes; ++p) {
    const int w = cvRound(0.4 * ap), h = cvRound(0.35 * ap);
    const cv::Rect win(cvRound(start.x - w / 2.0), cvRound(start.y - h / 2.0), w, h);
    const EyePatch patch = preprocess_eye(img, win, 3, 0.15 * w * h);
    EXPECT_FALSE(patch.image.empty());
    const cv::Mat images[1] = {patch.image};
    const ProjectionJob jobs[1] = {{0, cv::Rect(0, 0, patch.image.cols, patch.image.rows)}};
    ProjectionResult res[1];
    EXPECT_TRUE(kernel->run(images, jobs, res).ok());
    f = fit_pupil(res[0], cv::Point2d(patch.window.tl()));
    EXPECT_TRUE(f.ok);
    start = f.centre;
  }
  return f;
}

// Pixel (x, y) of the drawn image covers [x, x+1) at 8x, so its centre is x + 0.5 in the
// drawing's coordinates: the fit's pixel-centre coordinates are the drawing's minus 0.5.
TEST(PupilFit, CentreOfAnOpenPupilWithAGlint) {
  const cv::Point2d pupil(40.3, 24.6);
  const cv::Mat img = draw_eye(pupil, {1.5, 1.0}, 10, 40);
  const PupilFit f = fit(img, {43, 22});
  EXPECT_NEAR(f.centre.x, pupil.x - 0.5, 0.35);
  EXPECT_NEAR(f.centre.y, pupil.y - 0.5, 0.35);
  EXPECT_GT(f.sigma_v, 1.5);
}

TEST(PupilFit, PupilCutByTheLowerLidKeepsItsCentre) {
  // Looking down: the lower lid covers the pupil's lower 3 px.
  const cv::Point2d pupil(40.0, 27.0);
  const cv::Mat img = draw_eye(pupil, {0, 0}, 10, 29.0);
  const PupilFit f = fit(img, {40, 25});
  EXPECT_NEAR(f.centre.x, pupil.x - 0.5, 0.4);
  EXPECT_NEAR(f.centre.y, pupil.y - 0.5, 0.8);
}

TEST(PupilFit, ClosedEyeHasASmallHeight) {
  const cv::Mat open = draw_eye({40, 25}, {0, 0}, 12, 38);
  const cv::Mat closed = draw_eye({40, 25}, {0, 0}, 24, 26);  // a 2 px slit
  const double h_open = fit(open, {40, 25}).sigma_v;
  auto kernel = make_projection_kernel_cpu();
  const EyePatch patch = preprocess_eye(closed, cv::Rect(28, 15, 23, 20), 3, 0.15 * 23 * 20);
  const cv::Mat images[1] = {patch.image};
  const ProjectionJob jobs[1] = {{0, cv::Rect(0, 0, patch.image.cols, patch.image.rows)}};
  ProjectionResult res[1];
  ASSERT_TRUE(kernel->run(images, jobs, res).ok());
  const PupilFit c = fit_pupil(res[0]);
  ASSERT_TRUE(c.ok);
  EXPECT_LT(c.sigma_v, 0.5 * h_open);
}

TEST(GaussianFit, MeanAndSpreadOfASampledGaussian) {
  std::vector<float> p(41);
  for (int u = 0; u < 41; ++u) p[u] = 10 + 100 * std::exp(-0.5 * std::pow((u - 17.25) / 3.0, 2));
  const GaussianFit g = fit_gaussian(p);  // floor = the minimum (10)
  ASSERT_TRUE(g.ok);
  EXPECT_NEAR(g.mu, 17.25, 0.01);       // eq. 6.4
  EXPECT_NEAR(g.sigma, 3.0, 0.05);      // the second moment (eq. 6.5 corrected)
  EXPECT_FALSE(fit_gaussian(std::vector<float>(9, 5.f)).ok);  // flat: no pupil
}

TEST(UnclipRowCentre, UncutBlobKeepsItsCentroid) {
  // A disc of radius 5 rows: widths taper at both ends.
  std::vector<float> rows(20, 0);
  // Row widths as fractions of an 11 px window (row means of a 0/255 mask).
  for (int v = 5; v <= 15; ++v) rows[v] = 255 * std::sqrt(std::max(0.0, 1 - std::pow((v - 10) / 5.5, 2)));
  EXPECT_DOUBLE_EQ(unclip_row_centre(rows, 11, 10.0), 10.0);
  // The same disc cut below row 11: the free top edge plus the radius.
  for (int v = 12; v < 20; ++v) rows[v] = 0;
  EXPECT_NEAR(unclip_row_centre(rows, 11, 8.5), 4.5 + 5.5, 1e-9);  // widest row: 11 px
}

}  // namespace
}  // namespace gazeflow
