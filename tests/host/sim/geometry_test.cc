// The rendered images obey rig.yml exactly (triangulated head points within 1 mm) and the
// docs/formats.md angle convention (the nose moves the way the matrices say).
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "engine/geometry/rotation.h"
#include "host/io/rig_yaml.h"
#include "host/sim/simulator.h"
#include "sim_test_util.h"

namespace gazeflow {
namespace {

// Renders frame 0 with and without markers on `names`, locates each marker in both views,
// triangulates with the rig loaded back from rig.yml and returns the worst 3D error (mm).
double worst_triangulation_error(SimOptions o, const std::vector<std::string>& names) {
  o.noise = 0;
  o.aperture_mm = 0;
  o.scenario = "yaw_sweep";
  std::unique_ptr<Simulator> plain;
  EXPECT_TRUE(Simulator::Create(o, &plain).ok());
  std::vector<cv::Vec3d> pts;
  for (const auto& n : names) {
    cv::Vec3d p;
    EXPECT_TRUE(plain->head().landmark(n, &p)) << n;
    pts.push_back(p);
  }
  SimOptions om = o;
  om.markers = pts;
  std::unique_ptr<Simulator> marked;
  EXPECT_TRUE(Simulator::Create(om, &marked).ok());
  cv::Mat l0, r0, l1, r1;
  plain->render(0, &l0, &r0, nullptr);
  marked->render(0, &l1, &r1, nullptr);

  const std::string dir = ::testing::TempDir() + "/sim_geometry_rig";
  std::filesystem::create_directories(dir);
  EXPECT_TRUE(save_rig(dir + "/rig.yml", plain->rig()).ok());
  StereoRig rig;
  EXPECT_TRUE(load_rig(dir + "/rig.yml", &rig).ok());

  const auto blobs_r = test::blob_centroids(r1, r0), blobs_l = test::blob_centroids(l1, l0);
  EXPECT_EQ(blobs_r.size(), pts.size());
  EXPECT_EQ(blobs_l.size(), pts.size());
  cv::Matx33d R;
  cv::Vec3d t;
  Simulator::head_pose(plain->state(0), &R, &t);
  double worst = 0;
  for (const auto& p : pts) {
    const cv::Vec3d X = R * p + t;
    // Associate each marker with its blob: the nearest one to its projection (the blobs are
    // centimetres apart, so this only pairs them; the measurement is the centroid).
    auto nearest = [](const std::vector<cv::Point2d>& blobs, const cv::Point2d& q) {
      cv::Point2d best(-1e9, -1e9);
      for (const auto& b : blobs)
        if (cv::norm(b - q) < cv::norm(best - q)) best = b;
      return best;
    };
    std::vector<cv::Point3d> obj = {cv::Point3d(X[0], X[1], X[2])};
    std::vector<cv::Point2d> pr, pl;
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), rig.right.K, rig.right.D, pr);
    cv::Vec3d rvec;
    cv::Rodrigues(rig.R, rvec);
    cv::projectPoints(obj, rvec, rig.T, rig.left.K, rig.left.D, pl);
    const cv::Point2d mr = nearest(blobs_r, pr[0]), ml = nearest(blobs_l, pl[0]);
    EXPECT_LT(cv::norm(mr - pr[0]), 3.0);
    EXPECT_LT(cv::norm(ml - pl[0]), 3.0);
    // Undistort to ideal pixels, then triangulate with the rig's projection matrices.
    std::vector<cv::Point2d> ur, ul;
    cv::undistortPoints(std::vector<cv::Point2d>{mr}, ur, rig.right.K, rig.right.D, cv::noArray(), rig.right.K);
    cv::undistortPoints(std::vector<cv::Point2d>{ml}, ul, rig.left.K, rig.left.D, cv::noArray(), rig.left.K);
    cv::Mat X4;
    cv::triangulatePoints(cv::Mat(rig.projection_right()), cv::Mat(rig.projection_left()), ur, ul, X4);
    X4.convertTo(X4, CV_64F);
    const cv::Vec3d Xt(X4.at<double>(0) / X4.at<double>(3), X4.at<double>(1) / X4.at<double>(3),
                       X4.at<double>(2) / X4.at<double>(3));
    worst = std::max(worst, cv::norm(Xt - X));
  }
  std::printf("worst triangulation error %.3f mm over %zu markers\n", worst, pts.size());
  return worst;
}

const std::vector<std::string> kMarked = {"forehead", "cheek_right", "cheek_left", "chin",
                                          "nose_bridge", "brow_left"};

TEST(SimGeometry, TriangulatedMarkersWithinOneMillimetreFullResolution) {
  EXPECT_LT(worst_triangulation_error(SimOptions(), kMarked), 1.0);
}

TEST(SimGeometry, TriangulatedMarkersWithDistortion) {
  SimOptions o = test::reduced_options("yaw_sweep", 1.5);
  o.distortion_k1 = -0.25;
  o.marker_radius_mm = 3.0;
  EXPECT_LT(worst_triangulation_error(o, kMarked), 1.0);
}

TEST(SimGeometry, RenderedSurfacePointsAgreeBetweenViews) {
  // The 3D point seen at a right-camera pixel, projected into the left camera, is the point
  // the left view shows there (up to the pixel footprint, ~0.5 mm at 750 mm).
  SimOptions o = test::reduced_options("yaw_sweep", 2);
  o.noise = 0;
  std::unique_ptr<Simulator> sim;
  ASSERT_TRUE(Simulator::Create(o, &sim).ok());
  cv::Mat l, r;
  sim->render(0, &l, &r, nullptr);
  const StereoRig rig = sim->rig();
  int checked = 0;
  for (int y = 200; y < 320; y += 12)
    for (int x = 300; x < 400; x += 12) {
      cv::Vec3d X, Y;
      SimObject obj;
      if (!sim->point_at(SimCam::kRight, x, y, &X, &obj) || obj != kObjHead) continue;
      const cv::Vec3d Xl = rig.R * X + rig.T;
      const cv::Matx33d& K = rig.left.K;
      const int u = cvRound(K(0, 0) * Xl[0] / Xl[2] + K(0, 2)), v = cvRound(K(1, 1) * Xl[1] / Xl[2] + K(1, 2));
      ASSERT_TRUE(sim->point_at(SimCam::kLeft, u, v, &Y, &obj));
      if (obj != kObjHead) continue;  // hidden from the left camera (e.g. behind the nose)
      // Same surface: depth along the left ray agrees unless the left camera sees another part.
      if (cv::norm(X - Y) < 5) {
        EXPECT_LT(cv::norm(X - Y), 1.5);
        ++checked;
      }
    }
  EXPECT_GT(checked, 40);
}

// Image position of the nose tip marker at a given head rotation.
cv::Point2d nose_in_image(Simulator* plain, Simulator* marked, const YawPitchRoll& ypr) {
  SceneState s = plain->state(0);
  s.head = ypr;
  cv::Mat r0, r1;
  plain->render_state(s, 1, nullptr, &r0);
  marked->render_state(s, 1, nullptr, &r1);
  const auto b = test::blob_centroids(r1, r0);
  EXPECT_EQ(b.size(), 1u);
  return b.empty() ? cv::Point2d(0, 0) : b[0];
}

TEST(SimGeometry, AngleConventionMovesTheNoseAsTheMatricesSay) {
  SimOptions o = test::reduced_options("yaw_sweep", 2);
  o.noise = 0;
  o.aperture_mm = 0;
  std::unique_ptr<Simulator> plain, marked;
  ASSERT_TRUE(Simulator::Create(o, &plain).ok());
  cv::Vec3d nose;
  ASSERT_TRUE(plain->head().landmark("nose_tip", &nose));
  o.markers = {nose};
  o.marker_radius_mm = 3;
  ASSERT_TRUE(Simulator::Create(o, &marked).ok());
  const StereoRig rig = plain->rig();
  const cv::Vec3d t = plain->state(0).head_t;
  auto predicted = [&](const YawPitchRoll& a) {
    const cv::Vec3d X = rotation_from_ypr(a) * nose + t;
    return cv::Point2d(rig.right.K(0, 0) * X[0] / X[2] + rig.right.K(0, 2),
                       rig.right.K(1, 1) * X[1] / X[2] + rig.right.K(1, 2));
  };
  const cv::Point2d c0 = nose_in_image(plain.get(), marked.get(), {});
  struct Case {
    YawPitchRoll a;
    int axis;  // image axis that must move: 0 = u, 1 = v
  };
  // From R = Ry Rx Rz and the nose at -z (in front), below the centre (+y): positive yaw
  // moves it towards -x (image left), positive pitch towards +y (down), positive roll
  // towards -x (the nose swings round the centre of the head).
  const Case cases[] = {{{12, 0, 0}, 0}, {{0, 12, 0}, 1}, {{0, 0, 12}, 0}};
  const int expected_sign[] = {-1, +1, -1};
  for (int i = 0; i < 3; ++i) {
    const cv::Point2d dp = predicted(cases[i].a) - predicted({});
    const double d_pred = cases[i].axis == 0 ? dp.x : dp.y;
    EXPECT_EQ(d_pred > 0 ? 1 : -1, expected_sign[i]) << "matrix derivation, case " << i;
    const cv::Point2d dr = nose_in_image(plain.get(), marked.get(), cases[i].a) - c0;
    const double d_rend = cases[i].axis == 0 ? dr.x : dr.y;
    EXPECT_GT(std::abs(d_rend), 3.0) << "case " << i;
    EXPECT_EQ(d_rend > 0 ? 1 : -1, expected_sign[i]) << "rendered, case " << i;
    EXPECT_NEAR(d_rend, d_pred, 1.0) << "case " << i;
  }
}

}  // namespace
}  // namespace gazeflow
