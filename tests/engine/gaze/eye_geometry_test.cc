// Eye direction from a pupil (eq. 6.6-6.12 in ray-sphere form): known pupil positions at
// known poses give the known eye angles, in either camera; and near rest, frontal, it agrees
// with the thesis' first-order formulas.
#include "engine/gaze/eye_geometry.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/gaze/zones.h"
#include "engine/geometry/rotation.h"
#include "tests/engine/test_rig.h"

namespace gazeflow {
namespace {

constexpr double kR = 12.0;
const cv::Vec3d kRest(0, 0, -1);
const cv::Vec3d kPupil(-32, -10, -80);  // model frame: the subject's right pupil at rest

// Pixel of the pupil when the eyes turn by (eye_yaw, eye_pitch) at pose `pose`.
cv::Point2d pupil_pixel(const StereoRig& rig, Camera cam, const Pose& pose, double ey, double ep) {
  const cv::Vec3d c = eyeball_centre(kPupil, kRest, kR);
  const cv::Vec3d p = pose.apply(c + kR * eye_direction_in_head(ey, ep));
  cv::Point2d px;
  EXPECT_TRUE(project(rig, cam, p, &px));
  return px;
}

class EyeDirection : public ::testing::TestWithParam<std::tuple<double, double, double, int>> {};

TEST_P(EyeDirection, RecoversTheEyeAngles) {
  const auto [head_yaw, ey, ep, cam_i] = GetParam();
  const StereoRig rig = testing::converged_test_rig(true);
  const Camera cam = static_cast<Camera>(cam_i);
  const Pose pose{rotation_from_ypr({head_yaw, 8, -3}), cv::Vec3d(20, -15, 760)};
  const cv::Point2d px = pupil_pixel(rig, cam, pose, ey, ep);
  const EyeRay ray = make_eye_ray(rig, cam, pose, kPupil, kRest, px);
  const cv::Vec3d d = eye_direction(ray, kR);
  double y, p;
  eye_angles_from_rest(pose.R.t() * d, kRest, &y, &p);
  EXPECT_NEAR(y, ey, 1e-3);
  EXPECT_NEAR(p, ep, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(PosesAndCameras, EyeDirection,
                         ::testing::Values(std::make_tuple(0.0, 0.0, 0.0, 0),
                                           std::make_tuple(0.0, 20.0, -10.0, 0),
                                           std::make_tuple(25.0, -30.0, 12.0, 0),
                                           std::make_tuple(-20.0, 15.0, 20.0, 1),
                                           std::make_tuple(10.0, 35.0, -25.0, 1)));

TEST(EyeDirection, AgreesWithTheThesisFormulasNearRestFrontally) {
  // eq. 6.6-6.11 for the right camera, head frontal: d_H pixels at depth x_ze are
  // d_H x_ze / f mm (eq. 6.9 with cos 0 = 1), and e_y = asin(d_Hp / r) (eq. 6.11).
  const StereoRig rig = testing::converged_test_rig(false);
  const Pose pose{cv::Matx33d::eye(), cv::Vec3d(32, 10, 760)};  // the pupil on the axis
  for (double ey : {3.0, 6.0}) {
    const cv::Point2d rest = pupil_pixel(rig, Camera::kRight, pose, 0, 0);
    const cv::Point2d px = pupil_pixel(rig, Camera::kRight, pose, ey, 0);
    const double x_ze = pose.apply(kPupil)[2];                 // eq. 6.8
    const double d_hp = (rest.x - px.x) * x_ze / 1400.0;       // eq. 6.6, 6.9 (yaw 0)
    const double thesis = std::asin(d_hp / kR) * 180 / M_PI;   // eq. 6.11
    const EyeRay ray = make_eye_ray(rig, Camera::kRight, pose, kPupil, kRest, px);
    double y, p;
    eye_angles_from_rest(eye_direction(ray, kR), kRest, &y, &p);
    EXPECT_NEAR(y, ey, 1e-3);
    // The first-order form is off by the pupil's depth change (r (1 - cos e)) only.
    EXPECT_NEAR(thesis, ey, 0.05 * ey);
  }
}

TEST(EyeDirection, RayMissingTheSphereGivesItsNearestPoint) {
  const StereoRig rig = testing::converged_test_rig(false);
  const Pose pose{cv::Matx33d::eye(), cv::Vec3d(0, 0, 760)};
  cv::Point2d px;
  ASSERT_TRUE(project(rig, Camera::kRight, pose.apply(kPupil + cv::Vec3d(30, 0, 0)), &px));
  const EyeRay ray = make_eye_ray(rig, Camera::kRight, pose, kPupil, kRest, px);
  const cv::Vec3d d = eye_direction(ray, kR);
  EXPECT_NEAR(cv::norm(d), 1.0, 1e-9);
  double y, p;
  eye_angles_from_rest(d, kRest, &y, &p);
  EXPECT_LT(y, -60);  // towards +x, the side the pupil was pushed to
}

}  // namespace
}  // namespace gazeflow
