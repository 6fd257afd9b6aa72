// Gaze ray construction and nearest-zone lookup (§6.1.6).
#include "engine/gaze/zones.h"

#include <algorithm>
#include <cmath>

#include "engine/geometry/rotation.h"

namespace gazeflow {
namespace {
constexpr double kDeg = M_PI / 180.0;
}

cv::Vec3d eye_direction_in_head(double eye_yaw_deg, double eye_pitch_deg) {
  const cv::Matx33d R = rotation_from_ypr({eye_yaw_deg, eye_pitch_deg, 0.0});
  return R * cv::Vec3d(0, 0, -1);
}

void eye_angles_from_direction(const cv::Vec3d& d, double* eye_yaw_deg, double* eye_pitch_deg) {
  // Ry(y)·Rx(p)·(0,0,-1) = (-sin y cos p, sin p, -cos y cos p).
  const double n = cv::norm(d);
  const cv::Vec3d u = n > 0 ? d / n : cv::Vec3d(0, 0, -1);
  *eye_pitch_deg = std::asin(std::clamp(u[1], -1.0, 1.0)) / kDeg;
  *eye_yaw_deg = std::atan2(-u[0], -u[2]) / kDeg;
}

GazeRay gaze_ray(const cv::Matx33d& R, const cv::Vec3d& t, const cv::Vec3d& origin_in_head,
                 double eye_yaw_deg, double eye_pitch_deg) {
  GazeRay ray;
  ray.origin = t + R * origin_in_head;                              // eq. 6.13
  ray.dir = R * eye_direction_in_head(eye_yaw_deg, eye_pitch_deg);  // eq. 6.14
  ray.dir /= cv::norm(ray.dir);
  return ray;
}

double angle_to_point_deg(const GazeRay& ray, const cv::Vec3d& point) {
  const cv::Vec3d v = point - ray.origin;
  const double n = cv::norm(v) * cv::norm(ray.dir);
  if (n <= 0) return 0.0;
  // atan2(|g × v|, g·v) is eq. 6.16's distance turned into an angle, stable near 0 and 180.
  return std::atan2(cv::norm(ray.dir.cross(v)), ray.dir.dot(v)) / kDeg;
}

int find_zone(const std::vector<Zone>& zones, const GazeRay& ray) {
  int best = -1;
  double best_angle = 0;
  for (size_t i = 0; i < zones.size(); ++i) {
    const double a = angle_to_point_deg(ray, zones[i].center);
    if (a > zones[i].radius_deg) continue;
    if (best < 0 || a < best_angle) {
      best = static_cast<int>(i);
      best_angle = a;
    }
  }
  return best;
}

std::string zone_name(const std::vector<Zone>& zones, const GazeRay& ray) {
  const int i = find_zone(zones, ray);
  return i < 0 ? std::string() : zones[i].name;
}

}  // namespace gazeflow
