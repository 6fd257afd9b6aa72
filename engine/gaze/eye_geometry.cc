// Ray-sphere form of eq. 6.6-6.12.
#include "engine/gaze/eye_geometry.h"

#include <cmath>

#include "engine/gaze/zones.h"
#include "engine/geometry/rotation.h"

namespace gazeflow {

EyeRay make_eye_ray(const StereoRig& rig, Camera camera, const Pose& pose,
                    const cv::Vec3d& pupil_model, const cv::Vec3d& v0_model,
                    const cv::Point2d& pupil_px) {
  EyeRay r;
  r.origin = camera_centre(rig, camera);
  const cv::Vec3d far = backproject(rig, camera, pupil_px, 1000.0);
  r.dir = far - r.origin;
  r.dir /= cv::norm(r.dir);
  r.pupil0 = pose.apply(pupil_model);
  r.v0 = pose.R * v0_model;
  r.v0 /= cv::norm(r.v0);
  return r;
}

cv::Vec3d eye_direction(const EyeRay& ray, double radius) {
  const cv::Vec3d c = ray.pupil0 - radius * ray.v0;
  const cv::Vec3d oc = c - ray.origin;
  const double b = ray.dir.dot(oc);
  const double disc = b * b - oc.dot(oc) + radius * radius;
  cv::Vec3d p;
  if (disc >= 0) {
    p = ray.origin + (b - std::sqrt(disc)) * ray.dir;  // the side facing the camera
  } else {
    const cv::Vec3d closest = ray.origin + b * ray.dir;
    const cv::Vec3d d = closest - c;
    p = c + radius * d / cv::norm(d);
  }
  cv::Vec3d dir = p - c;
  return dir / cv::norm(dir);
}

void eye_angles_from_rest(const cv::Vec3d& dir_model, const cv::Vec3d& v0_model,
                          double* eye_yaw_deg, double* eye_pitch_deg) {
  // Undo V0's yaw from -z so that the rest direction reads (0, 0).
  const double v0_yaw = std::atan2(-v0_model[0], -v0_model[2]) * 180.0 / M_PI;
  const cv::Matx33d Rv = rotation_from_ypr({v0_yaw, 0.0, 0.0});
  eye_angles_from_direction(Rv.t() * dir_model, eye_yaw_deg, eye_pitch_deg);
}

}  // namespace gazeflow
