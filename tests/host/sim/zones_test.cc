// Gaze ray and zone lookup: nearest zone within its radius, eye angle round trip.
#include <gtest/gtest.h>

#include "engine/gaze/zones.h"
#include "host/io/zones_yaml.h"

namespace gazeflow {
namespace {

TEST(SimZones, EyeAnglesRoundTrip) {
  for (double y : {-40.0, -5.0, 0.0, 30.0})
    for (double p : {-25.0, 0.0, 12.0}) {
      double y2, p2;
      eye_angles_from_direction(eye_direction_in_head(y, p), &y2, &p2);
      EXPECT_NEAR(y, y2, 1e-9);
      EXPECT_NEAR(p, p2, 1e-9);
    }
  // Positive pitch looks down (+y), positive yaw towards -x (docs/formats.md matrices).
  EXPECT_GT(eye_direction_in_head(0, 10)[1], 0);
  EXPECT_LT(eye_direction_in_head(10, 0)[0], 0);
}

TEST(SimZones, NearestZoneWithinRadius) {
  const std::vector<Zone> zones = default_cabin_zones();
  const cv::Vec3d origin(0, -10, 650);
  for (const auto& z : zones) {
    GazeRay ray{origin, (z.center - origin) / cv::norm(z.center - origin)};
    EXPECT_EQ(zone_name(zones, ray), z.name);
  }
  GazeRay cam{origin, cv::Vec3d(0, 0, -1)};  // looking at the rig: between road and dashboard
  EXPECT_EQ(zone_name(zones, cam), "");
  GazeRay back{origin, cv::Vec3d(0, 0, 1)};
  EXPECT_EQ(find_zone(zones, back), -1);
}

}  // namespace
}  // namespace gazeflow
