// The vertical face cylinder of §4.2.1: axis parallel to the camera y axis through (x, z),
// radius r — the thesis' parameter list θ = (x, z, r) of eq. 4.13-4.16.
#pragma once
#include <cmath>
#include <opencv2/core.hpp>

namespace gazeflow {

struct Cylinder {
  double x_mm = 0;  // axis position, camera frame at model creation
  double z_mm = 0;
  double radius_mm = 0;

  // Distance of X to the axis, measured in the x-z plane (y is along the axis).
  double axis_distance(const cv::Vec3d& X) const { return std::hypot(X[0] - x_mm, X[2] - z_mm); }
  // Eq. 4.14, E_k(θ) = sqrt((x - x_k)^2 + (z - z_k)^2) - r. The thesis prints "- r^2",
  // a typo: only "- r" is a distance to the surface (zero on it, in mm like the threshold).
  double residual(const cv::Vec3d& X) const { return axis_distance(X) - radius_mm; }
};

}  // namespace gazeflow
