// Yaw/pitch/roll <-> matrix, docs/formats.md convention.
#include "engine/geometry/rotation.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {
namespace {
constexpr double kDeg = M_PI / 180.0;
}

cv::Matx33d rotation_from_ypr(const YawPitchRoll& a) {
  const double cy = std::cos(a.yaw_deg * kDeg), sy = std::sin(a.yaw_deg * kDeg);
  const double cp = std::cos(a.pitch_deg * kDeg), sp = std::sin(a.pitch_deg * kDeg);
  const double cr = std::cos(a.roll_deg * kDeg), sr = std::sin(a.roll_deg * kDeg);
  const cv::Matx33d Ry(cy, 0, sy, 0, 1, 0, -sy, 0, cy);
  const cv::Matx33d Rx(1, 0, 0, 0, cp, -sp, 0, sp, cp);
  const cv::Matx33d Rz(cr, -sr, 0, sr, cr, 0, 0, 0, 1);
  return Ry * Rx * Rz;
}

YawPitchRoll ypr_from_rotation(const cv::Matx33d& R) {
  // Ry*Rx*Rz has R(1,2) = -sin(pitch), R(0,2)/R(2,2) = tan(yaw), R(1,0)/R(1,1) = tan(roll).
  YawPitchRoll a;
  a.pitch_deg = std::asin(std::clamp(-R(1, 2), -1.0, 1.0)) / kDeg;
  a.yaw_deg = std::atan2(R(0, 2), R(2, 2)) / kDeg;
  a.roll_deg = std::atan2(R(1, 0), R(1, 1)) / kDeg;
  return a;
}

double rotation_angle_deg(const cv::Matx33d& A, const cv::Matx33d& B) {
  const cv::Matx33d D = A * B.t();
  const double c = std::clamp((cv::trace(D) - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c) / kDeg;
}

}  // namespace gazeflow
