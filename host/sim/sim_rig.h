// The simulated stereo rig (§7.1) and the pinhole + OpenCV-distortion projection the renderer
// uses, identical to cv::projectPoints so that rig.yml describes the rendered images exactly.
#pragma once
#include <opencv2/core.hpp>

#include "engine/geometry/stereo_rig.h"
#include "host/sim/sim_options.h"

namespace gazeflow {

// Right camera = identity; the left camera sits at -x (baseline_mm to the left, seen from
// behind the rig) and is turned by convergence_deg about y so both optical axes meet on the
// right camera's axis at baseline / tan(convergence) (746 mm for 200 mm and 15 deg).
StereoRig make_sim_rig(const SimOptions& options);

// One camera of the rig as seen by the renderer: pose of the right camera frame in this
// camera (cam_from_right) and its intrinsics.
struct SimCamera {
  cv::Matx33d R = cv::Matx33d::eye();  // cam_from_right rotation
  cv::Vec3d t{0, 0, 0};                // cam_from_right translation, mm
  double fx = 1, fy = 1, cx = 0, cy = 0;
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  int width = 0, height = 0;

  static SimCamera right_of(const StereoRig& rig);
  static SimCamera left_of(const StereoRig& rig);
  // Camera centre in the right camera frame.
  cv::Vec3d center_in_right() const { return -(R.t() * t); }
  // Pixel of a point given in THIS camera's frame (z > 0), OpenCV distortion model.
  cv::Point2d project_cam(const cv::Vec3d& X) const;
  bool distorted() const { return k1 != 0 || k2 != 0 || p1 != 0 || p2 != 0 || k3 != 0; }
};

}  // namespace gazeflow
