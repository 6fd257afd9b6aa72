// Projection and undistortion for the converged rig (eq. 4.1, 4.10 with lens distortion).
#include "engine/geometry/projection.h"

#include <cmath>
#include <limits>

namespace gazeflow {
namespace {

// Distortion in normalized coordinates, with its 2x2 Jacobian d(distorted)/d(undistorted).
cv::Point2d distort_unit(const cv::Matx<double, 1, 5>& D, const cv::Point2d& p,
                         cv::Matx22d* jacobian) {
  const double k1 = D(0), k2 = D(1), p1 = D(2), p2 = D(3), k3 = D(4);
  const double x = p.x, y = p.y;
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const cv::Point2d out(x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                        y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y);
  if (jacobian) {
    const double dradial_dr2 = k1 + r2 * (2 * k2 + 3 * k3 * r2);
    const double drad_dx = 2 * x * dradial_dr2, drad_dy = 2 * y * dradial_dr2;
    (*jacobian)(0, 0) = radial + x * drad_dx + 2 * p1 * y + 6 * p2 * x;
    (*jacobian)(0, 1) = x * drad_dy + 2 * p1 * x + 2 * p2 * y;
    (*jacobian)(1, 0) = y * drad_dx + 2 * p1 * x + 2 * p2 * y;
    (*jacobian)(1, 1) = radial + y * drad_dy + 6 * p1 * y + 2 * p2 * x;
  }
  return out;
}

}  // namespace

const CameraIntrinsics& intrinsics(const StereoRig& rig, Camera camera) {
  return camera == Camera::kRight ? rig.right : rig.left;
}

cv::Vec3d to_camera_frame(const StereoRig& rig, Camera camera, const cv::Vec3d& X_right) {
  return camera == Camera::kRight ? X_right : rig.R * X_right + rig.T;
}

cv::Vec3d camera_centre(const StereoRig& rig, Camera camera) {
  return camera == Camera::kRight ? cv::Vec3d(0, 0, 0) : cv::Vec3d(-(rig.R.t() * rig.T));
}

cv::Point2d distort_normalized(const CameraIntrinsics& cam, const cv::Point2d& normalized) {
  const cv::Point2d d = distort_unit(cam.D, normalized, nullptr);
  const cv::Vec3d px = cam.K * cv::Vec3d(d.x, d.y, 1.0);
  return {px[0] / px[2], px[1] / px[2]};
}

cv::Point2d undistort_to_normalized(const CameraIntrinsics& cam, const cv::Point2d& pixel) {
  const cv::Vec3d h = cam.K.inv() * cv::Vec3d(pixel.x, pixel.y, 1.0);
  const cv::Point2d target(h[0] / h[2], h[1] / h[2]);
  // Newton on distort_unit(p) = target from the distorted point itself; a step that does
  // not reduce the residual is halved (keeps strong barrel distortion from overshooting).
  cv::Point2d p = target;
  cv::Matx22d J;
  cv::Point2d r = distort_unit(cam.D, p, &J) - target;
  for (int it = 0; it < 30 && r.dot(r) > 1e-26; ++it) {
    const cv::Vec2d step = J.inv() * cv::Vec2d(r.x, r.y);
    double scale = 1.0;
    for (int halving = 0; halving < 8; ++halving, scale *= 0.5) {
      const cv::Point2d candidate(p.x - scale * step[0], p.y - scale * step[1]);
      cv::Matx22d Jc;
      const cv::Point2d rc = distort_unit(cam.D, candidate, &Jc) - target;
      if (rc.dot(rc) < r.dot(r)) {
        p = candidate;
        r = rc;
        J = Jc;
        break;
      }
    }
    if (scale < 1.0 / 128) break;  // no descent: converged to machine precision
  }
  return p;
}

cv::Point2d undistort_pixel(const CameraIntrinsics& cam, const cv::Point2d& pixel) {
  const cv::Point2d n = undistort_to_normalized(cam, pixel);
  const cv::Vec3d px = cam.K * cv::Vec3d(n.x, n.y, 1.0);
  return {px[0] / px[2], px[1] / px[2]};
}

bool project(const StereoRig& rig, Camera camera, const cv::Vec3d& X_right, cv::Point2d* pixel) {
  const cv::Vec3d Xc = to_camera_frame(rig, camera, X_right);
  if (!(Xc[2] > 0)) return false;
  *pixel = distort_normalized(intrinsics(rig, camera), {Xc[0] / Xc[2], Xc[1] / Xc[2]});
  return true;
}

std::vector<cv::Point2d> project(const StereoRig& rig, Camera camera,
                                 std::span<const cv::Vec3d> X_right) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  std::vector<cv::Point2d> out(X_right.size(), cv::Point2d(kNan, kNan));
  for (size_t i = 0; i < X_right.size(); ++i) project(rig, camera, X_right[i], &out[i]);
  return out;
}

cv::Vec3d backproject(const StereoRig& rig, Camera camera, const cv::Point2d& pixel,
                      double depth_mm) {
  const cv::Point2d n = undistort_to_normalized(intrinsics(rig, camera), pixel);
  const cv::Vec3d Xc(n.x * depth_mm, n.y * depth_mm, depth_mm);
  if (camera == Camera::kRight) return Xc;
  return rig.R.t() * (Xc - rig.T);
}

}  // namespace gazeflow
