// Rig construction from SimOptions and the camera projection.
#include "host/sim/sim_rig.h"

#include <cmath>

#include "engine/geometry/rotation.h"

namespace gazeflow {

StereoRig make_sim_rig(const SimOptions& o) {
  StereoRig rig;
  rig.image_width = o.width;
  rig.image_height = o.height;
  rig.fps = o.fps;
  CameraIntrinsics k;
  k.K = cv::Matx33d(o.focal_px, 0, (o.width - 1) * 0.5, 0, o.focal_px, (o.height - 1) * 0.5, 0,
                    0, 1);
  k.D(0) = o.distortion_k1;
  rig.right = k;
  rig.left = k;
  // right_from_left = Ry(+c): the left camera's z axis, (sin c, 0, cos c) in the right frame,
  // points from its centre (-B, 0, 0) towards (0, 0, B / tan c). X_left = R X_right + T with
  // R = Ry(-c), T = -R C_left.
  const cv::Matx33d right_from_left = rotation_from_ypr({o.convergence_deg, 0, 0});
  rig.R = right_from_left.t();
  const cv::Vec3d c_left(-o.baseline_mm, 0, 0);
  rig.T = -(rig.R * c_left);
  return rig;
}

namespace {
SimCamera from_intrinsics(const CameraIntrinsics& in, int w, int h) {
  SimCamera c;
  c.fx = in.K(0, 0), c.fy = in.K(1, 1), c.cx = in.K(0, 2), c.cy = in.K(1, 2);
  c.k1 = in.D(0), c.k2 = in.D(1), c.p1 = in.D(2), c.p2 = in.D(3), c.k3 = in.D(4);
  c.width = w, c.height = h;
  return c;
}
}  // namespace

SimCamera SimCamera::right_of(const StereoRig& rig) {
  return from_intrinsics(rig.right, rig.image_width, rig.image_height);
}

SimCamera SimCamera::left_of(const StereoRig& rig) {
  SimCamera c = from_intrinsics(rig.left, rig.image_width, rig.image_height);
  c.R = rig.R;
  c.t = rig.T;
  return c;
}

cv::Point2d SimCamera::project_cam(const cv::Vec3d& X) const {
  const double x = X[0] / X[2], y = X[1] / X[2];
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return {fx * xd + cx, fy * yd + cy};
}

}  // namespace gazeflow
