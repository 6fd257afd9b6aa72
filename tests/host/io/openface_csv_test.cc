// host/io/openface_csv: OpenFace's rotation and gaze-angle conventions on known poses, and
// its row format.
#include "host/io/openface_csv.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace gazeflow {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double deg) {
  return Eigen::AngleAxisd(deg * kDeg, axis).toRotationMatrix();
}

TEST(OpenFaceRotation, SingleAxesKeepTheirAngleInRadians) {
  double r[3];
  openface_rotation(30, 0, 0, r);  // yaw: about the camera's y axis
  EXPECT_NEAR(r[0], 0, 1e-12);
  EXPECT_NEAR(r[1], 30 * kDeg, 1e-12);
  EXPECT_NEAR(r[2], 0, 1e-12);
  openface_rotation(0, -20, 0, r);  // pitch: about x
  EXPECT_NEAR(r[0], -20 * kDeg, 1e-12);
  EXPECT_NEAR(r[1], 0, 1e-12);
  openface_rotation(0, 0, 12, r);  // roll: about z
  EXPECT_NEAR(r[2], 12 * kDeg, 1e-12);
}

TEST(OpenFaceRotation, XyzAnglesGiveTheSameMatrixAsYawPitchRoll) {
  const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                        Z = Eigen::Vector3d::UnitZ();
  for (const auto& [yaw, pitch, roll] : {std::tuple{25.0, -10.0, 5.0}, std::tuple{-80.0, 30.0, -15.0},
                                         std::tuple{60.0, 45.0, 20.0}}) {
    double r[3];
    openface_rotation(yaw, pitch, roll, r);
    const Eigen::Matrix3d ours = rot(Y, yaw) * rot(X, pitch) * rot(Z, roll);
    // OpenFace's Euler2RotationMatrix: R = Rx * Ry * Rz.
    const Eigen::Matrix3d theirs = rot(X, r[0] / kDeg) * rot(Y, r[1] / kDeg) * rot(Z, r[2] / kDeg);
    EXPECT_LT((ours - theirs).norm(), 1e-12) << yaw << " " << pitch << " " << roll;
  }
}

TEST(OpenFaceGaze, AnglesAreZeroIntoTheCameraAndSignedLikeOpenFace) {
  double ax, ay;
  const double into[3] = {0, 0, -1};
  openface_gaze_angles(into, &ax, &ay);
  EXPECT_NEAR(ax, 0, 1e-12);
  EXPECT_NEAR(ay, 0, 1e-12);
  const double right[3] = {std::sin(10 * kDeg), 0, -std::cos(10 * kDeg)};  // right in the image
  openface_gaze_angles(right, &ax, &ay);
  EXPECT_NEAR(ax, 10 * kDeg, 1e-12);
  EXPECT_NEAR(ay, 0, 1e-12);
  const double down[3] = {0, std::sin(15 * kDeg), -std::cos(15 * kDeg)};  // y is down
  openface_gaze_angles(down, &ax, &ay);
  EXPECT_NEAR(ay, 15 * kDeg, 1e-12);
}

TEST(OpenFaceRow, KnownPoseAndAFrameWithout) {
  PoseRow r;
  r.frame = 7;
  r.time_s = 7 / 30.0;
  r.success = true;
  r.confidence = 0.876;
  r.yaw_deg = 30;
  r.pitch_deg = 0;
  r.roll_deg = 0;
  r.tx_mm = 12.34;
  r.ty_mm = -5.06;
  r.tz_mm = 712.5;
  r.gaze_d[0] = std::sin(10 * kDeg);
  r.gaze_d[1] = 0;
  r.gaze_d[2] = -std::cos(10 * kDeg);
  EXPECT_EQ(format_openface_row(r),
            "7,0,0.233,0.88,1,0.173648,0.000000,-0.984808,0.173648,0.000000,-0.984808,0.175,"
            "0.000,12.3,-5.1,712.5,0.000,0.524,0.000");
  PoseRow lost;
  lost.frame = 8;
  lost.time_s = 8 / 30.0;
  EXPECT_EQ(format_openface_row(lost),
            "8,0,0.267,0.00,0,0.000000,0.000000,0.000000,0.000000,0.000000,0.000000,0.000,"
            "0.000,0.0,0.0,0.0,0.000,0.000,0.000");
  // A pose without a gaze: OpenFace's zero gaze, the pose kept.
  PoseRow head = r;
  head.gaze_d[0] = head.gaze_d[1] = head.gaze_d[2] = kNoValue;
  EXPECT_NE(format_openface_row(head).find(",0.000000,0.000000,0.000000,0.000,0.000,12.3,"),
            std::string::npos);
  // The header has a name for every field.
  int commas_header = 0, commas_row = 0;
  for (const char* c = kOpenFaceHeader; *c; ++c) commas_header += *c == ',';
  for (char c : format_openface_row(r)) commas_row += c == ',';
  EXPECT_EQ(commas_header, commas_row);
}

}  // namespace
}  // namespace gazeflow
