// Triangulation on the converged rig: exact recovery, graceful noise, bad-match errors.
#include "tests/engine/test_rig.h"
#include "engine/geometry/triangulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"

namespace gazeflow {
namespace {

StereoRig make_rig(bool distortion) { return testing::converged_test_rig(distortion); }

// Points a face could occupy: in both views, 450-1300 mm from the right camera.
std::vector<cv::Vec3d> visible_points(const StereoRig& rig, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-180, 120), z(450, 1300);
  const cv::Rect image(0, 0, rig.image_width, rig.image_height);
  std::vector<cv::Vec3d> pts;
  while (static_cast<int>(pts.size()) < n) {
    const cv::Vec3d X(xy(rng), xy(rng), z(rng));
    cv::Point2d r, l;
    if (project(rig, Camera::kRight, X, &r) && project(rig, Camera::kLeft, X, &l) &&
        image.contains(r) && image.contains(l))
      pts.push_back(X);
  }
  return pts;
}

class TriangulationExact : public ::testing::TestWithParam<bool> {};

TEST_P(TriangulationExact, RecoversPointsFromExactProjections) {
  const StereoRig rig = make_rig(GetParam());
  std::mt19937 rng(7);
  const std::vector<cv::Vec3d> X = visible_points(rig, 300, rng);
  const std::vector<cv::Point2d> r = project(rig, Camera::kRight, X);
  const std::vector<cv::Point2d> l = project(rig, Camera::kLeft, X);
  for (bool refine : {false, true}) {
    TriangulationOptions opt;
    opt.refine = refine;
    const std::vector<TriangulatedPoint> t = triangulate(rig, r, l, opt);
    ASSERT_EQ(t.size(), X.size());
    double worst_mm = 0, worst_px = 0;
    for (size_t i = 0; i < X.size(); ++i) {
      ASSERT_TRUE(t[i].valid);
      worst_mm = std::max(worst_mm, cv::norm(t[i].X - X[i]));
      worst_px = std::max(worst_px, t[i].max_error_px());
    }
    EXPECT_LT(worst_mm, 0.01) << "refine=" << refine;
    EXPECT_LT(worst_px, 1e-4) << "refine=" << refine;
  }
}

INSTANTIATE_TEST_SUITE_P(Distortion, TriangulationExact, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Distorted" : "Pinhole"; });

// Pixel noise sigma: the 3D error grows roughly linearly with sigma and stays within the
// stereo depth resolution z^2 sigma / (f b); reprojection errors track sigma.
TEST(Triangulation, DegradesGracefullyWithNoise) {
  const StereoRig rig = make_rig(true);
  std::mt19937 rng(11);
  const std::vector<cv::Vec3d> X = visible_points(rig, 400, rng);
  const std::vector<cv::Point2d> r0 = project(rig, Camera::kRight, X);
  const std::vector<cv::Point2d> l0 = project(rig, Camera::kLeft, X);
  double previous = 0;
  for (double sigma : {0.1, 0.3, 1.0}) {
    std::normal_distribution<double> noise(0, sigma);
    std::vector<cv::Point2d> r = r0, l = l0;
    for (size_t i = 0; i < X.size(); ++i) {
      r[i] += cv::Point2d(noise(rng), noise(rng));
      l[i] += cv::Point2d(noise(rng), noise(rng));
    }
    const std::vector<TriangulatedPoint> t = triangulate(rig, r, l);
    double sum_ratio = 0, sum_err = 0, sum_px = 0;
    for (size_t i = 0; i < X.size(); ++i) {
      ASSERT_TRUE(t[i].valid);
      const double resolution = X[i][2] * X[i][2] * sigma / (1400.0 * 200.0);
      sum_ratio += cv::norm(t[i].X - X[i]) / resolution;
      sum_err += cv::norm(t[i].X - X[i]);
      sum_px += t[i].max_error_px();
    }
    const double n = static_cast<double>(X.size());
    EXPECT_LT(sum_ratio / n, 2.0) << "sigma " << sigma;     // mean error ~ depth resolution
    EXPECT_GT(sum_err / n, previous) << "sigma " << sigma;  // monotone in sigma
    EXPECT_LT(sum_px / n, 2.0 * sigma) << "sigma " << sigma;
    previous = sum_err / n;
  }
}

TEST(Triangulation, RefinementDoesNotIncreaseReprojectionError) {
  const StereoRig rig = make_rig(true);
  std::mt19937 rng(3);
  const std::vector<cv::Vec3d> X = visible_points(rig, 100, rng);
  std::normal_distribution<double> noise(0, 0.8);
  for (const cv::Vec3d& p : X) {
    cv::Point2d r, l;
    project(rig, Camera::kRight, p, &r);
    project(rig, Camera::kLeft, p, &l);
    r += cv::Point2d(noise(rng), noise(rng));
    l += cv::Point2d(noise(rng), noise(rng));
    TriangulationOptions linear;
    linear.refine = false;
    const TriangulatedPoint a = triangulate(rig, r, l, linear);
    const TriangulatedPoint b = triangulate(rig, r, l);
    const double ea = std::hypot(a.error_right_px, a.error_left_px);
    const double eb = std::hypot(b.error_right_px, b.error_left_px);
    EXPECT_LE(eb, ea + 1e-9);
  }
}

TEST(Triangulation, WrongMatchShowsLargeReprojectionError) {
  const StereoRig rig = make_rig(false);
  const cv::Vec3d X(20, -30, 780);
  cv::Point2d r, l;
  ASSERT_TRUE(project(rig, Camera::kRight, X, &r));
  ASSERT_TRUE(project(rig, Camera::kLeft, X, &l));
  // A match 8 px off the epipolar line cannot be explained by any 3D point.
  const TriangulatedPoint t = triangulate(rig, r, l + cv::Point2d(0, 8));
  ASSERT_TRUE(t.valid);
  EXPECT_GT(t.max_error_px(), 3.0);
  EXPECT_NEAR(t.error_right_px + t.error_left_px, 8.0, 0.5);  // split between the images
}

TEST(Triangulation, PointBehindTheRigIsInvalid) {
  const StereoRig rig = make_rig(false);
  // Pixels of a point behind both cameras (pinhole maths, not project(), which refuses).
  const cv::Vec3d X(30, 10, -700);
  auto pixel = [&](const cv::Vec3d& Xc) {
    const cv::Vec3d p = rig.right.K * (Xc / Xc[2]);
    return cv::Point2d(p[0], p[1]);
  };
  const TriangulatedPoint t = triangulate(rig, pixel(X), pixel(rig.R * X + rig.T));
  EXPECT_FALSE(t.valid);
  EXPECT_TRUE(std::isinf(t.max_error_px()));
}

TEST(Triangulation, MismatchedBatchIsEmpty) {
  const StereoRig rig = make_rig(false);
  const std::vector<cv::Point2d> r = {{1, 2}, {3, 4}};
  const std::vector<cv::Point2d> l = {{1, 2}};
  EXPECT_TRUE(triangulate(rig, r, l).empty());
}

}  // namespace
}  // namespace gazeflow
