// Feature view directions in the model frame.
#include "engine/track/view_direction.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

cv::Vec3d view_direction(const StereoRig& rig, const cv::Vec3d& X, Camera camera,
                         const Pose& right_from_model) {
  const cv::Vec3d d = right_from_model.R.t() * (camera_centre(rig, camera) - right_from_model.apply(X));
  return d / cv::norm(d);
}

double angle_between_deg(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace gazeflow
