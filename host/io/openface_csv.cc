// poses.csv rows (docs/formats.md) -> OpenFace 2.x CSV rows.
#include "host/io/openface_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

namespace gazeflow {

const char* const kOpenFaceHeader =
    "frame,face_id,timestamp,confidence,success,"
    "gaze_0_x,gaze_0_y,gaze_0_z,gaze_1_x,gaze_1_y,gaze_1_z,gaze_angle_x,gaze_angle_y,"
    "pose_Tx,pose_Ty,pose_Tz,pose_Rx,pose_Ry,pose_Rz";

namespace {

constexpr double kDeg = M_PI / 180.0;

bool has(double v) { return !std::isnan(v); }

std::string fixed(double v, int decimals) {
  if (std::fabs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // no "-0.000"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

void openface_rotation(double yaw_deg, double pitch_deg, double roll_deg, double r_xyz[3]) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Eigen::Matrix3d R = (AngleAxisd(yaw_deg * kDeg, Vector3d::UnitY()) *
                             AngleAxisd(pitch_deg * kDeg, Vector3d::UnitX()) *
                             AngleAxisd(roll_deg * kDeg, Vector3d::UnitZ()))
                                .toRotationMatrix();
  // R = Rx(a) Ry(b) Rz(c): R02 = sin b, R12 = -cos b sin a, R22 = cos b cos a,
  // R01 = -cos b sin c, R00 = cos b cos c (OpenFace's Euler2RotationMatrix). Eigen's
  // eulerAngles(0, 1, 2) would return the same rotation, but with a in [0, pi], so a
  // slightly-down pitch could come out as 180 degrees plus a flipped yaw and roll.
  r_xyz[1] = std::asin(std::clamp(R(0, 2), -1.0, 1.0));
  r_xyz[0] = std::atan2(-R(1, 2), R(2, 2));
  r_xyz[2] = std::atan2(-R(0, 1), R(0, 0));
}

void openface_gaze_angles(const double d[3], double* angle_x, double* angle_y) {
  *angle_x = std::atan2(d[0], -d[2]);
  *angle_y = std::atan2(d[1], -d[2]);
}

std::string format_openface_row(const PoseRow& r) {
  const bool pose = r.success && has(r.yaw_deg) && has(r.pitch_deg) && has(r.roll_deg) &&
                    has(r.tx_mm) && has(r.ty_mm) && has(r.tz_mm);
  const bool gaze = pose && has(r.gaze_d[0]) && has(r.gaze_d[1]) && has(r.gaze_d[2]);
  std::string o = std::to_string(r.frame) + ",0," + fixed(r.time_s, 3) + ",";
  o += fixed(pose && has(r.confidence) ? r.confidence : 0.0, 2) + (pose ? ",1" : ",0");
  // One gaze direction for both eyes: gazeflow estimates the two eyes' common direction
  // (chapter 6), so gaze_0 (the subject's right eye) and gaze_1 repeat it.
  for (int eye = 0; eye < 2; ++eye)
    for (int k = 0; k < 3; ++k) o += "," + fixed(gaze ? r.gaze_d[k] : 0.0, 6);
  double ax = 0, ay = 0;
  if (gaze) openface_gaze_angles(r.gaze_d, &ax, &ay);
  o += "," + fixed(ax, 3) + "," + fixed(ay, 3);
  double rot[3] = {0, 0, 0};
  if (pose) openface_rotation(r.yaw_deg, r.pitch_deg, r.roll_deg, rot);
  for (double t : {r.tx_mm, r.ty_mm, r.tz_mm}) o += "," + fixed(pose ? t : 0.0, 1);
  for (double a : rot) o += "," + fixed(a, 3);
  return o;
}

}  // namespace gazeflow
