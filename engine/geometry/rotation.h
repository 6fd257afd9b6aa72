// The docs/formats.md angle convention: R = Ry(yaw) * Rx(pitch) * Rz(roll), degrees,
// right-handed matrices in the right camera frame.
#pragma once
#include <opencv2/core.hpp>

namespace gazeflow {

struct YawPitchRoll {
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;
};

cv::Matx33d rotation_from_ypr(const YawPitchRoll& ypr);
// Inverse of rotation_from_ypr for |pitch| < 90 deg.
YawPitchRoll ypr_from_rotation(const cv::Matx33d& R);
// Geodesic angle between two rotations, degrees.
double rotation_angle_deg(const cv::Matx33d& A, const cv::Matx33d& B);

}  // namespace gazeflow
