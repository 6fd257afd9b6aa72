// Vertical-cylinder RANSAC (§4.2.1) on synthetic faces with outliers and a nose.
#include "engine/model/cylinder_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace gazeflow {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A point on the front of a vertical cylinder: azimuth a from the -z direction.
cv::Vec3d on_cylinder(const Cylinder& c, double a_deg, double y, double radial_offset = 0) {
  const double r = c.radius_mm + radial_offset;
  return {c.x_mm + r * std::sin(a_deg * kDeg), y, c.z_mm - r * std::cos(a_deg * kDeg)};
}

struct SyntheticFace {
  std::vector<cv::Vec3d> points;
  std::vector<int> kind;  // 0 surface, 1 nose, 2 outlier
};

// n_surface points on the cylinder (noise sigma), nose points 15-30 mm proud of the
// surface near azimuth 0, and uniformly scattered outliers (30% of the total).
SyntheticFace make_face(const Cylinder& c, int n_surface, int n_nose, double sigma,
                        std::mt19937& rng) {
  SyntheticFace f;
  std::uniform_real_distribution<double> az(-70, 70), y(-80, 80), nose_az(-8, 8), nose_h(15, 30),
      nose_y(-20, 30);
  std::normal_distribution<double> noise(0, sigma);
  for (int i = 0; i < n_surface; ++i) {
    f.points.push_back(on_cylinder(c, az(rng), y(rng), noise(rng)));
    f.kind.push_back(0);
  }
  for (int i = 0; i < n_nose; ++i) {
    f.points.push_back(on_cylinder(c, nose_az(rng), nose_y(rng), nose_h(rng)));
    f.kind.push_back(1);
  }
  const int n_outliers = static_cast<int>(std::round(0.3 * (n_surface + n_nose) / 0.7));
  std::uniform_real_distribution<double> ox(c.x_mm - 160, c.x_mm + 160),
      oz(c.z_mm - 200, c.z_mm + 150), oy(-120, 120);
  for (int i = 0; i < n_outliers; ++i) {
    f.points.push_back({ox(rng), oy(rng), oz(rng)});
    f.kind.push_back(2);
  }
  return f;
}

TEST(CylinderFit, AlgebraicAndGeometricFitsAreExactOnAnArc) {
  const Cylinder truth{-25, 820, 80};
  std::vector<cv::Vec3d> pts;
  for (double a = -60; a <= 60; a += 10) pts.push_back(on_cylinder(truth, a, a));
  Cylinder c;
  ASSERT_TRUE(fit_circle_algebraic(pts, &c));
  EXPECT_NEAR(c.x_mm, truth.x_mm, 1e-6);
  EXPECT_NEAR(c.z_mm, truth.z_mm, 1e-6);
  EXPECT_NEAR(c.radius_mm, truth.radius_mm, 1e-6);
  Cylinder g{c.x_mm + 10, c.z_mm - 15, c.radius_mm + 12};
  ASSERT_TRUE(fit_circle_geometric(pts, &g));
  EXPECT_NEAR(g.x_mm, truth.x_mm, 1e-6);
  EXPECT_NEAR(g.z_mm, truth.z_mm, 1e-6);
  EXPECT_NEAR(g.radius_mm, truth.radius_mm, 1e-6);
  const std::vector<cv::Vec3d> line = {{0, 0, 800}, {10, 0, 800}, {20, 0, 800}};
  EXPECT_FALSE(fit_circle_algebraic(line, &c));
}

TEST(CylinderFit, ResidualIsTheDistanceToTheSurface) {
  // Eq. 4.14 with the "- r" reading: 0 on the surface, +5 mm 5 mm outside it.
  const Cylinder c{0, 800, 80};
  EXPECT_NEAR(c.residual(on_cylinder(c, 30, 12)), 0, 1e-9);
  EXPECT_NEAR(c.residual(on_cylinder(c, -45, 0, 5)), 5, 1e-9);
  EXPECT_NEAR(c.residual({0, 0, 800}), -80, 1e-9);
}

TEST(CylinderFit, RansacRecoversTheCylinderDespiteOutliersAndNose) {
  const Cylinder truth{-30, 830, 80};
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937 data_rng(100 + seed);
    const SyntheticFace face = make_face(truth, 60, 10, 0.5, data_rng);
    std::mt19937 rng(seed);
    CylinderFitResult result;
    ASSERT_TRUE(fit_vertical_cylinder(face.points, {}, rng, &result).ok());
    EXPECT_NEAR(result.cylinder.x_mm, truth.x_mm, 1.0) << "seed " << seed;
    EXPECT_NEAR(result.cylinder.z_mm, truth.z_mm, 1.0) << "seed " << seed;
    EXPECT_NEAR(result.cylinder.radius_mm, truth.radius_mm, 1.0) << "seed " << seed;
    EXPECT_LT(result.rms_mm, 1.0);
    int surface_in = 0;
    for (size_t i = 0; i < face.points.size(); ++i) {
      if (face.kind[i] == 1) {
        EXPECT_FALSE(result.inliers[i]) << "nose point " << i << " is an inlier";
      }
      if (face.kind[i] == 0 && result.inliers[i]) ++surface_in;
    }
    EXPECT_GE(surface_in, 58);
    EXPECT_LE(result.iterations, CylinderFitOptions{}.max_iterations);
  }
}

TEST(CylinderFit, SameSeedSameResult) {
  const Cylinder truth{10, 760, 85};
  std::mt19937 data_rng(9);
  const SyntheticFace face = make_face(truth, 40, 8, 1.0, data_rng);
  CylinderFitResult a, b;
  std::mt19937 r1(42), r2(42);
  ASSERT_TRUE(fit_vertical_cylinder(face.points, {}, r1, &a).ok());
  ASSERT_TRUE(fit_vertical_cylinder(face.points, {}, r2, &b).ok());
  EXPECT_EQ(a.cylinder.x_mm, b.cylinder.x_mm);
  EXPECT_EQ(a.cylinder.z_mm, b.cylinder.z_mm);
  EXPECT_EQ(a.cylinder.radius_mm, b.cylinder.radius_mm);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(CylinderFit, AxisInFrontOfThePointsIsRejected) {
  // Points on the back half of a cylinder (a hollow facing the camera) are not a face.
  const Cylinder c{0, 800, 80};
  std::vector<cv::Vec3d> pts;
  for (double a = 120; a <= 240; a += 5) pts.push_back(on_cylinder(c, a, a - 180));
  std::mt19937 rng(1);
  CylinderFitResult result;
  const Status s = fit_vertical_cylinder(pts, {}, rng, &result);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("no plausible cylinder"), std::string::npos) << s.message();
}

TEST(CylinderFit, TooFewPointsAndBadOptionsFail) {
  std::mt19937 rng(1);
  CylinderFitResult result;
  const std::vector<cv::Vec3d> six(6, cv::Vec3d(0, 0, 800));
  EXPECT_FALSE(fit_vertical_cylinder(six, {}, rng, &result).ok());
  CylinderFitOptions bad;
  bad.inlier_threshold_mm = 0;
  EXPECT_FALSE(bad.Check().ok());
  bad = {};
  bad.confidence = 1.0;
  EXPECT_FALSE(bad.Check().ok());
  bad = {};
  bad.min_radius_mm = 300;
  EXPECT_FALSE(bad.Check().ok());
  EXPECT_TRUE(CylinderFitOptions{}.Check().ok());
}

}  // namespace
}  // namespace gazeflow
