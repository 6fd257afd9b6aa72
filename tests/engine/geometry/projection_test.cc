// Projection / undistortion of the converged rig against OpenCV's own model.
#include "tests/engine/test_rig.h"
#include "engine/geometry/projection.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

#include "engine/geometry/rotation.h"

namespace gazeflow {
namespace {

StereoRig make_rig(bool distortion) { return testing::converged_test_rig(distortion); }

std::vector<cv::Vec3d> face_points(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-150, 150), z(450, 1400);
  std::vector<cv::Vec3d> pts;
  for (int i = 0; i < n; ++i) pts.push_back({xy(rng), xy(rng), z(rng)});
  return pts;
}

TEST(Projection, CameraCentres) {
  const StereoRig rig = make_rig(false);
  EXPECT_LT(cv::norm(camera_centre(rig, Camera::kRight)), 1e-12);
  EXPECT_LT(cv::norm(camera_centre(rig, Camera::kLeft) - cv::Vec3d(-200, 0, 0)), 1e-9);
  // Both optical axes meet near 746 mm on the right camera's axis.
  cv::Point2d px;
  ASSERT_TRUE(project(rig, Camera::kLeft, {0, 0, 200 / std::tan(15 * M_PI / 180)}, &px));
  EXPECT_NEAR(px.x, 696, 1e-6);
  EXPECT_NEAR(px.y, 520, 1e-6);
}

TEST(Projection, MatchesCvProjectPoints) {
  const StereoRig rig = make_rig(true);
  std::mt19937 rng(1);
  const std::vector<cv::Vec3d> pts = face_points(200, rng);
  for (Camera cam : {Camera::kRight, Camera::kLeft}) {
    const cv::Matx33d R = cam == Camera::kRight ? cv::Matx33d::eye() : rig.R;
    const cv::Vec3d t = cam == Camera::kRight ? cv::Vec3d(0, 0, 0) : rig.T;
    cv::Vec3d rvec;
    cv::Rodrigues(R, rvec);
    std::vector<cv::Point3d> obj(pts.begin(), pts.end());
    std::vector<cv::Point2d> expected;
    cv::projectPoints(obj, rvec, t, cv::Mat(intrinsics(rig, cam).K),
                      cv::Mat(intrinsics(rig, cam).D), expected);
    const std::vector<cv::Point2d> got = project(rig, cam, pts);
    for (size_t i = 0; i < pts.size(); ++i) EXPECT_LT(cv::norm(got[i] - expected[i]), 1e-7) << i;
  }
}

TEST(Projection, UndistortInvertsDistortAcrossTheImage) {
  const StereoRig rig = make_rig(true);
  double worst = 0;
  for (Camera cam : {Camera::kRight, Camera::kLeft}) {
    const CameraIntrinsics& in = intrinsics(rig, cam);
    for (int v = 0; v < rig.image_height; v += 52) {
      for (int u = 0; u < rig.image_width; u += 58) {
        const cv::Point2d px(u, v);
        const cv::Point2d n = undistort_to_normalized(in, px);
        worst = std::max(worst, cv::norm(distort_normalized(in, n) - px));
      }
    }
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(Projection, UndistortAgreesWithOpenCvIterative) {
  const StereoRig rig = make_rig(true);
  std::vector<cv::Point2d> px = {{10, 12}, {696, 520}, {1300, 1000}, {400, 900}};
  std::vector<cv::Point2d> cv_n;
  cv::undistortPoints(
      px, cv_n, cv::Mat(rig.left.K), cv::Mat(rig.left.D), cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-15));
  for (size_t i = 0; i < px.size(); ++i)
    EXPECT_LT(cv::norm(undistort_to_normalized(rig.left, px[i]) - cv_n[i]), 1e-7) << i;
}

TEST(Projection, UndistortPixelIsIdentityWithoutDistortion) {
  const StereoRig rig = make_rig(false);
  const cv::Point2d px(123.25, 987.5);
  EXPECT_LT(cv::norm(undistort_pixel(rig.left, px) - px), 1e-9);
}

TEST(Projection, BehindTheCameraIsRejected) {
  const StereoRig rig = make_rig(false);
  cv::Point2d px(-7, -7);
  EXPECT_FALSE(project(rig, Camera::kRight, {0, 0, -100}, &px));
  EXPECT_EQ(px, cv::Point2d(-7, -7));
  const std::vector<cv::Vec3d> pts = {{0, 0, -100}, {0, 0, 700}};
  const std::vector<cv::Point2d> out = project(rig, Camera::kLeft, pts);
  EXPECT_TRUE(std::isnan(out[0].x));
  EXPECT_FALSE(std::isnan(out[1].x));
}

TEST(Projection, BackprojectRoundTrip) {
  const StereoRig rig = make_rig(true);
  for (Camera cam : {Camera::kRight, Camera::kLeft}) {
    const cv::Point2d px(300.5, 700.25);
    const cv::Vec3d X = backproject(rig, cam, px, 820);
    EXPECT_NEAR(to_camera_frame(rig, cam, X)[2], 820, 1e-9);
    cv::Point2d back;
    ASSERT_TRUE(project(rig, cam, X, &back));
    EXPECT_LT(cv::norm(back - px), 1e-7);
  }
}

}  // namespace
}  // namespace gazeflow
