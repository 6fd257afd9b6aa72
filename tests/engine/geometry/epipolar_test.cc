// Epipolar matrices, curves and the 7-px band cover of the converged rig.
#include "tests/engine/test_rig.h"
#include "engine/geometry/epipolar.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"

namespace gazeflow {
namespace {

StereoRig make_rig(bool distortion) { return testing::converged_test_rig(distortion); }

double distance_to_polyline(const cv::Point2d& q, const std::vector<cv::Point2d>& p) {
  double best = 1e300;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const cv::Point2d d = p[i + 1] - p[i];
    const double len2 = d.dot(d);
    const double t = len2 > 0 ? std::clamp((q - p[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, cv::norm(q - (p[i] + t * d)));
  }
  return best;
}

bool in_any(const std::vector<cv::Rect>& windows, const cv::Point& c) {
  return std::any_of(windows.begin(), windows.end(),
                     [&](const cv::Rect& r) { return r.contains(c); });
}

TEST(Epipolar, FundamentalMatrixHoldsForUndistortedPixels) {
  const StereoRig rig = make_rig(true);
  const cv::Matx33d F = fundamental_matrix(rig);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-150, 150), z(450, 1400);
  for (int i = 0; i < 100; ++i) {
    const cv::Vec3d X(xy(rng), xy(rng), z(rng));
    cv::Point2d r, l;
    ASSERT_TRUE(project(rig, Camera::kRight, X, &r));
    ASSERT_TRUE(project(rig, Camera::kLeft, X, &l));
    const cv::Point2d ur = undistort_pixel(rig.right, r), ul = undistort_pixel(rig.left, l);
    const cv::Vec3d line = F * cv::Vec3d(ur.x, ur.y, 1);
    const double dist = std::abs(line.dot(cv::Vec3d(ul.x, ul.y, 1))) / std::hypot(line[0], line[1]);
    EXPECT_LT(dist, 1e-6) << i;
  }
}

TEST(Epipolar, CurveSamplesAreTheRayProjections) {
  const StereoRig rig = make_rig(true);
  const cv::Vec3d X(-40, 25, 910);
  cv::Point2d r, l;
  ASSERT_TRUE(project(rig, Camera::kRight, X, &r));
  ASSERT_TRUE(project(rig, Camera::kLeft, X, &l));
  const EpipolarCurve one = epipolar_curve(rig, Camera::kRight, r, 910, 910, 2);
  ASSERT_EQ(one.pixels.size(), 2u);
  EXPECT_LT(cv::norm(one.pixels[0] - l), 1e-6);
  const EpipolarCurve curve = epipolar_curve(rig, Camera::kRight, r, 400, 1500, 50);
  ASSERT_EQ(curve.pixels.size(), 50u);
  EXPECT_NEAR(curve.depth_mm.front(), 400, 1e-9);
  EXPECT_NEAR(curve.depth_mm.back(), 1500, 1e-9);
  EXPECT_LT(distance_to_polyline(l, curve.pixels), 0.05);
  EXPECT_TRUE(epipolar_curve(rig, Camera::kRight, r, 900, 800, 10).pixels.empty());
}

struct BandCase {
  bool distortion;
  Camera source;
};

class EpipolarBand : public ::testing::TestWithParam<BandCase> {};

// Every integer candidate centre within 3.5 px of the curve, and so the true match of a point
// at any depth of the range, lies in a window; windows stay small and few.
TEST_P(EpipolarBand, WindowsCoverTheBandAndTheTrueMatch) {
  const StereoRig rig = make_rig(GetParam().distortion);
  const Camera source = GetParam().source;
  const Camera target = source == Camera::kRight ? Camera::kLeft : Camera::kRight;
  const EpipolarBandOptions opt;
  const cv::Rect image(0, 0, rig.image_width, rig.image_height);
  int checked = 0, true_matches = 0;
  for (int v = 120; v < rig.image_height; v += 200) {
    for (int u = 100; u < rig.image_width; u += 240) {
      const cv::Point2d px(u + 0.3, v - 0.4);
      const std::vector<cv::Rect> windows = epipolar_search_windows(rig, source, px, opt);
      ASSERT_FALSE(windows.empty());
      EXPECT_LE(windows.size(), 16u);
      for (const cv::Rect& w : windows) {
        EXPECT_LE(w.width, opt.max_window_size_px);
        EXPECT_LE(w.height, opt.max_window_size_px);
        EXPECT_EQ(w & image, w);
      }
      const EpipolarCurve dense =
          epipolar_curve(rig, source, px, opt.min_depth_mm, opt.max_depth_mm, 4000);
      for (double z : {400.0, 480.0, 620.0, 750.0, 900.0, 1200.0, 1500.0}) {
        cv::Point2d m;
        ASSERT_TRUE(project(rig, target, backproject(rig, source, px, z), &m));
        const cv::Point mi(std::lround(m.x), std::lround(m.y));
        if (!image.contains(mi)) continue;
        EXPECT_TRUE(in_any(windows, mi)) << "pixel " << px << " depth " << z << " match " << m;
        ++true_matches;
        for (int dy = -5; dy <= 5; ++dy) {
          for (int dx = -5; dx <= 5; ++dx) {
            const cv::Point c(mi.x + dx, mi.y + dy);
            if (!image.contains(c) ||
                distance_to_polyline(c, dense.pixels) > opt.band_width_px / 2.0)
              continue;
            EXPECT_TRUE(in_any(windows, c)) << "band pixel " << c << " of " << px;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_GT(true_matches, 100);
  EXPECT_GT(checked, 1000);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, EpipolarBand,
    ::testing::Values(BandCase{false, Camera::kRight}, BandCase{true, Camera::kRight},
                      BandCase{false, Camera::kLeft}, BandCase{true, Camera::kLeft}),
    [](const auto& info) {
      return std::string(info.param.distortion ? "Distorted" : "Pinhole") +
             (info.param.source == Camera::kRight ? "RightToLeft" : "LeftToRight");
    });

TEST(Epipolar, WindowsHugTheLine) {
  // The cover is tight: its area is a small multiple of band width x curve length.
  const StereoRig rig = make_rig(false);
  const cv::Point2d r(696, 520);
  const EpipolarBandOptions opt;
  const std::vector<cv::Rect> windows = epipolar_search_windows(rig, Camera::kRight, r, opt);
  const EpipolarCurve ends =
      epipolar_curve(rig, Camera::kRight, r, opt.min_depth_mm, opt.max_depth_mm, 2);
  const double length = cv::norm(ends.pixels[1] - ends.pixels[0]);
  double area = 0;
  for (const cv::Rect& w : windows) area += w.area();
  EXPECT_GT(length, 300);  // ~470 px from 400 to 1500 mm on this rig
  EXPECT_LT(area, 2.0 * length * opt.band_width_px);
  // Centre pixel of a horizontal-ish line: windows are 8-10 px tall.
  for (const cv::Rect& w : windows) EXPECT_LE(w.height, 12);
}

TEST(Epipolar, InvalidOptionsGiveNoWindow) {
  const StereoRig rig = make_rig(false);
  EpipolarBandOptions opt;
  opt.min_depth_mm = 1000;
  opt.max_depth_mm = 500;
  EXPECT_TRUE(epipolar_search_windows(rig, Camera::kRight, {600, 500}, opt).empty());
  opt = {};
  opt.max_window_size_px = 5;
  EXPECT_TRUE(epipolar_search_windows(rig, Camera::kRight, {600, 500}, opt).empty());
}

}  // namespace
}  // namespace gazeflow
