// The thesis-like converged rig the engine tests share: right camera = reference, left
// camera 200 mm to its left (x = -200) toed in by 15 deg, so the optical axes meet at
// z = 200 / tan 15 deg ~ 746 mm; 1392x1040, f = 1400 px, optional lens distortion.
#pragma once
#include "engine/geometry/rotation.h"
#include "engine/geometry/stereo_rig.h"

namespace gazeflow::testing {

inline StereoRig converged_test_rig(bool distortion) {
  StereoRig rig;
  rig.image_width = 1392;
  rig.image_height = 1040;
  rig.right.K = rig.left.K = cv::Matx33d(1400, 0, 696, 0, 1400, 520, 0, 0, 1);
  if (distortion) {
    rig.right.D = cv::Matx<double, 1, 5>(-0.08, 0.05, 0.0005, -0.0003, 0.01);
    rig.left.D = cv::Matx<double, 1, 5>(-0.1, 0.08, -0.0004, 0.0006, -0.02);
  }
  rig.R = rotation_from_ypr({-15, 0, 0});
  rig.T = -(rig.R * cv::Vec3d(-200, 0, 0));
  return rig;
}

}  // namespace gazeflow::testing
