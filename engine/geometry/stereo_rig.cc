// Projection matrices of the rig, right camera as reference (eq. 4.10).
#include "engine/geometry/stereo_rig.h"

namespace gazeflow {

cv::Matx34d StereoRig::projection_right() const {
  cv::Matx34d Rt = cv::Matx34d::eye();
  return right.K * Rt;
}

cv::Matx34d StereoRig::projection_left() const {
  cv::Matx34d Rt;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) Rt(r, c) = R(r, c);
    Rt(r, 3) = T[r];
  }
  return left.K * Rt;
}

}  // namespace gazeflow
