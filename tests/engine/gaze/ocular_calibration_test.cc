// Online ocular calibration (§6.1.5): fixations on known zones recover a driver's ocular
// radius and rest offset from the prior; fixations that miss the zone, or moments that are
// not fixations, leave the estimate alone.
#include "engine/gaze/ocular_calibration.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/geometry/rotation.h"
#include "tests/engine/test_rig.h"

namespace gazeflow {
namespace {

const cv::Vec3d kRest(0, 0, -1);
const cv::Vec3d kPupils[2] = {{-32, -10, -80}, {32, -10, -80}};
const std::vector<Zone> kZones{{"road_center", {0, -900, -2100}, 9},
                               {"mirror_left", {900, -90, 150}, 8},
                               {"mirror_right", {-2200, -280, -420}, 7},
                               {"dashboard", {0, 200, 0}, 8}};

// A driver whose eyes have radius `r` and whose rest pupil was measured `offset` (deg) off.
struct Driver {
  double r;
  double off_yaw, off_pitch;
  StereoRig rig = testing::converged_test_rig(false);
  Pose model_pose{cv::Matx33d::eye(), cv::Vec3d(0, 0, 760)};  // right_from_model at creation

  // The rays a frame gives when the head (yaw) looks so that the gaze meets `target`
  // (+ a per-frame jitter in deg).
  std::vector<EyeRay> frame(double head_yaw, const cv::Vec3d& target, double jx, double jy,
                            cv::Vec3d* origin) const {
    Pose pose = model_pose;
    pose.R = rotation_from_ypr({head_yaw, 0, 0});
    const cv::Vec3d o = pose.apply(0.5 * (kPupils[0] + kPupils[1]) - r * kRest);
    *origin = o;
    cv::Vec3d g = target - o;
    double ey, ep;
    eye_angles_from_direction(pose.R.t() * (g / cv::norm(g)), &ey, &ep);
    std::vector<EyeRay> rays;
    for (const cv::Vec3d& pupil : kPupils) {
      // The true eye turns by (ey, ep); the model's rest pupil was measured with the eye at
      // +off, so the pupils read (ey - off, ep - off) and the calibration must add off back.
      const cv::Vec3d c = pupil - r * kRest;
      const cv::Vec3d p = pose.apply(c + r * eye_direction_in_head(ey + jx - off_yaw, ep + jy - off_pitch));
      for (Camera cam : {Camera::kRight, Camera::kLeft}) {
        cv::Point2d px;
        EXPECT_TRUE(project(rig, cam, p, &px));
        rays.push_back(make_eye_ray(rig, cam, pose, pupil, kRest, px));
      }
    }
    return rays;
  }
};

// Fixations: each zone in turn, 15 frames each, the head turned part of the way.
void drive(const Driver& d, OcularCalibration* cal, int rounds, std::mt19937* rng) {
  std::normal_distribution<double> jitter(0, 1.0);
  const double head_yaws[4] = {0, 25, -40, 0};
  for (int k = 0; k < rounds; ++k)
    for (int z = 0; z < 4; ++z) {
      const double jx = jitter(*rng), jy = jitter(*rng);  // where in the zone this fixation lands
      for (int f = 0; f < 15; ++f) {
        cv::Vec3d origin;
        const auto rays = d.frame(head_yaws[z], kZones[z].center, jx, jy, &origin);
        const Pose pose{rotation_from_ypr({head_yaws[z], 0, 0}), {}};
        cal->add_frame(rays, pose.R, kZones, z, origin);
      }
      cal->add_frame({}, cv::Matx33d::eye(), kZones, -1, {});  // a saccade between zones
    }
}

TEST(OcularCalibration, StartsAtThePrior) {
  OcularCalibration cal;
  EXPECT_DOUBLE_EQ(cal.radius_mm(), 12.0);
  EXPECT_EQ(cal.offset_yaw_deg(), 0);
  EXPECT_FALSE(cal.converged());
}

TEST(OcularCalibration, RecoversRadiusAndOffsetFromFixations) {
  Driver d{13.5, 2.0, -1.5};
  OcularCalibration cal;
  std::mt19937 rng(3);
  drive(d, &cal, 2, &rng);
  // A few fixations move the estimate from the prior towards the driver...
  EXPECT_GT(cal.radius_mm(), 12.3);
  EXPECT_FALSE(cal.converged());
  const double early = cal.radius_mm();
  drive(d, &cal, 10, &rng);
  // ... and enough of them (fixations land ~1 deg from the zone centres) settle it. The
  // radius is weakly observable from four zones (the data cost changes by ~25 % between 11
  // and 15 mm), so the prior still holds it back; the offsets are well determined.
  EXPECT_GT(cal.radius_mm(), early);
  EXPECT_GT(cal.radius_mm(), 12.4);
  EXPECT_NEAR(cal.offset_yaw_deg(), 2.0, 0.5);
  EXPECT_NEAR(cal.offset_pitch_deg(), -1.5, 0.5);
  EXPECT_NEAR(cal.pitch_gain(), 1.0, 0.1);
  EXPECT_TRUE(cal.converged());
}

TEST(OcularCalibration, ShortGlancesAndNonSalientZonesDoNotCalibrate) {
  Driver d{14.5, 3.0, 0.0};
  OcularCalibrationOptions o;
  o.salient_zones = {"mirror_left"};
  o.min_fixation_frames = 20;  // longer than every fixation drive() makes
  OcularCalibration cal(o);
  std::mt19937 rng(5);
  drive(d, &cal, 3, &rng);
  EXPECT_DOUBLE_EQ(cal.radius_mm(), 12.0);
  EXPECT_EQ(cal.samples(), 0);
}

TEST(OcularCalibration, OptionsAreChecked) {
  OcularCalibrationOptions o;
  EXPECT_TRUE(o.Check().ok());
  o.prior_mm = 30;
  EXPECT_FALSE(o.Check().ok());
  o = {};
  o.min_fixation_frames = 1;
  EXPECT_FALSE(o.Check().ok());
}

}  // namespace
}  // namespace gazeflow
