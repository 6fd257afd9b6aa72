// Gaze ray and fixation-zone classification (§6.1.5–6.1.6, eqs. 6.13–6.16): the zone whose
// centre direction, seen from the gaze origin, lies within its angular radius of the gaze.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gazeflow {

// One key fixation area (docs/formats.md zones.yml), right camera frame.
struct Zone {
  std::string name;
  cv::Vec3d center{0, 0, 0};  // mm
  double radius_deg = 10;     // angular radius seen from the head
};

struct GazeRay {
  cv::Vec3d origin{0, 0, 0};  // mm, right camera frame
  cv::Vec3d dir{0, 0, -1};    // unit
};

// Eye-in-head direction for eye yaw/pitch (degrees), head frame: Ry(yaw)·Rx(pitch)·(0,0,-1),
// the docs/formats.md convention applied to the eye (zero = looking along the face normal, -z).
cv::Vec3d eye_direction_in_head(double eye_yaw_deg, double eye_pitch_deg);
// Inverse of eye_direction_in_head for a unit (or any non-zero) head-frame direction.
void eye_angles_from_direction(const cv::Vec3d& dir_in_head, double* eye_yaw_deg,
                               double* eye_pitch_deg);

// Gaze ray in the camera frame (eqs. 6.13–6.14): origin T + R·origin_in_head, direction
// R·eye_direction_in_head(eye angles).
GazeRay gaze_ray(const cv::Matx33d& cam_from_head_R, const cv::Vec3d& cam_from_head_t,
                 const cv::Vec3d& origin_in_head, double eye_yaw_deg, double eye_pitch_deg);

// Angle in degrees between the ray direction and the direction from the origin to `point`.
double angle_to_point_deg(const GazeRay& ray, const cv::Vec3d& point);

// Index of the zone the ray falls in: among zones whose centre is within radius_deg of the
// gaze, the one at the smallest angle; -1 when none.
int find_zone(const std::vector<Zone>& zones, const GazeRay& ray);
// Same, returning the zone name ("" when none).
std::string zone_name(const std::vector<Zone>& zones, const GazeRay& ray);

}  // namespace gazeflow
