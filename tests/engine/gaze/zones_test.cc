// Zone classification (eq. 6.16 with zone sizes) and the eye-angle convention.
#include "engine/gaze/zones.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "engine/geometry/rotation.h"

namespace gazeflow {
namespace {

const std::vector<Zone> kZones{{"road_center", {0, -900, -2100}, 9},
                               {"mirror_left", {900, -90, 150}, 8},
                               {"gps", {-480, 110, 30}, 8}};

TEST(Zones, GazeAtAZoneCentreClassifiesToIt) {
  const cv::Vec3d origin(0, -10, 680);
  for (size_t i = 0; i < kZones.size(); ++i) {
    GazeRay ray{origin, kZones[i].center - origin};
    ray.dir /= cv::norm(ray.dir);
    EXPECT_EQ(find_zone(kZones, ray), static_cast<int>(i));
    EXPECT_EQ(zone_name(kZones, ray), kZones[i].name);
  }
}

TEST(Zones, OutsideEveryRadiusIsNoZone) {
  GazeRay ray{{0, -10, 680}, {0, 1, 0}};  // straight down at the floor
  EXPECT_EQ(find_zone(kZones, ray), -1);
  EXPECT_EQ(zone_name(kZones, ray), "");
}

TEST(Zones, JustInsideAndJustOutsideTheRadius) {
  const cv::Vec3d origin(0, -10, 680);
  const cv::Vec3d c = kZones[0].center - origin;
  for (double off : {8.9, 9.1}) {
    // Turn the direction to the centre by `off` degrees about an axis perpendicular to it.
    cv::Vec3d axis = c.cross(cv::Vec3d(0, 1, 0));
    axis *= off * M_PI / 180 / cv::norm(axis);
    cv::Matx33d R;
    cv::Rodrigues(axis, R);
    GazeRay ray{origin, R * (c / cv::norm(c))};
    EXPECT_NEAR(angle_to_point_deg(ray, kZones[0].center), off, 1e-6);
    EXPECT_EQ(find_zone(kZones, ray), off < 9 ? 0 : -1);
  }
}

TEST(Zones, GazeRayComposesHeadAndEyes) {
  // eq. 6.13-6.14: head yaw 20 and eye yaw 10 look like a frontal head with eyes at 30.
  const GazeRay a = gaze_ray(rotation_from_ypr({20, 0, 0}), {0, 0, 700}, {0, 0, -80}, 10, 0);
  const GazeRay b = gaze_ray(cv::Matx33d::eye(), {0, 0, 700}, {0, 0, -80}, 30, 0);
  EXPECT_NEAR(cv::norm(a.dir - b.dir), 0, 1e-12);
  double y, p;
  eye_angles_from_direction(a.dir, &y, &p);
  EXPECT_NEAR(y, 30, 1e-9);
  EXPECT_NEAR(p, 0, 1e-9);
}

}  // namespace
}  // namespace gazeflow
