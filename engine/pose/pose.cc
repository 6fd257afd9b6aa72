// Pose algebra and the stereo frame conversion of eq. 5.14.
#include "engine/pose/pose.h"

namespace gazeflow {

Pose compose(const Pose& a_from_b, const Pose& b_from_c) {
  return {a_from_b.R * b_from_c.R, a_from_b.R * b_from_c.t + a_from_b.t};
}

Pose inverse(const Pose& a_from_b) {
  const cv::Matx33d Rt = a_from_b.R.t();
  return {Rt, -(Rt * a_from_b.t)};
}

Pose left_from_right(const StereoRig& rig) { return {rig.R, rig.T}; }

Pose to_left_camera(const Pose& right_from_model, const StereoRig& rig) {
  return compose(left_from_right(rig), right_from_model);
}

Pose to_right_camera(const Pose& left_from_model, const StereoRig& rig) {
  // eq. 5.14 with {R_c, T_c} = right_from_left, the inverse of the rig extrinsics.
  return compose(inverse(left_from_right(rig)), left_from_model);
}

bool project_normalized(const Pose& cam_from_model, const cv::Point3d& X, cv::Point2d* x) {
  const cv::Vec3d Xc = cam_from_model.apply(cv::Vec3d(X.x, X.y, X.z));
  if (!(Xc[2] > 0)) return false;
  *x = {Xc[0] / Xc[2], Xc[1] / Xc[2]};
  return true;
}

cv::Matx33d nearest_rotation(const cv::Matx33d& M) {
  cv::Matx33d U, Vt;
  cv::Matx31d w;
  cv::SVD::compute(M, w, U, Vt);
  cv::Matx33d D = cv::Matx33d::eye();
  if (cv::determinant(U * Vt) < 0) D(2, 2) = -1;
  return U * D * Vt;
}

}  // namespace gazeflow
