// Analytic derivative of the pinhole reprojection w.r.t. a right-multiplied axis-angle increment
// (eq. 5.15): d(exp([w]x) X)/dw = -[exp([w]x) X]x J_l(w).
#include "engine/pose/reprojection_cost.h"

#include <algorithm>
#include <cmath>

#include "engine/pose/so3.h"

namespace gazeflow {
namespace {
// Depth (mm) below which a point counts as behind the camera: its residual is computed at this
// depth so that a step that pushes points behind the camera looks bad and is rejected.
constexpr double kMinDepthMm = 1.0;

Eigen::Matrix3d to_eigen(const cv::Matx33d& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m(r, c);
  return e;
}
cv::Matx33d to_cv(const Eigen::Matrix3d& e) {
  cv::Matx33d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = e(r, c);
  return m;
}
}  // namespace

ReprojectionCost::ReprojectionCost(const std::vector<PoseView>& views,
                                   const Pose& ref_from_model0)
    : R0_(to_eigen(ref_from_model0.R)),
      t0_(ref_from_model0.t[0], ref_from_model0.t[1], ref_from_model0.t[2]) {
  for (int v = 0; v < static_cast<int>(views.size()); ++v) {
    const PoseView& pv = views[v];
    const Eigen::Vector3d tc(pv.cam_from_ref.t[0], pv.cam_from_ref.t[1], pv.cam_from_ref.t[2]);
    views_.push_back({to_eigen(pv.cam_from_ref.R), tc, pv.focal_px, std::sqrt(std::max(pv.weight, 0.0))});
    if (!pv.model_points || !pv.normalized_points) continue;
    const size_t n = std::min(pv.model_points->size(), pv.normalized_points->size());
    for (size_t i = 0; i < n; ++i) {
      if (pv.mask && (i >= pv.mask->size() || !(*pv.mask)[i])) continue;
      const cv::Point3d& X = (*pv.model_points)[i];
      const cv::Point2d& x = (*pv.normalized_points)[i];
      obs_.push_back({Eigen::Vector3d(X.x, X.y, X.z), Eigen::Vector2d(x.x, x.y), v, 1.0});
    }
  }
}

Pose ReprojectionCost::pose_at(const Eigen::Matrix<double, 6, 1>& p) const {
  const cv::Matx33d Rw = so3_exp(cv::Vec3d(p[0], p[1], p[2]));
  Pose pose;
  pose.R = to_cv(R0_) * Rw;
  pose.t = {t0_[0] + p[3], t0_[1] + p[4], t0_[2] + p[5]};
  return pose;
}

bool ReprojectionCost::operator()(const double* p, double* residuals, double* jacobian) const {
  const cv::Vec3d w(p[0], p[1], p[2]);
  const Eigen::Matrix3d Rw = to_eigen(so3_exp(w));
  const Eigen::Vector3d t = t0_ + Eigen::Vector3d(p[3], p[4], p[5]);
  Eigen::Matrix3d Jl;
  if (jacobian) Jl = to_eigen(so3_left_jacobian(w));
  const int rows = NumResiduals();

  for (int k = 0; k < static_cast<int>(obs_.size()); ++k) {
    const Observation& o = obs_[k];
    const ViewData& v = views_[o.view];
    const Eigen::Vector3d q = Rw * o.X;                      // model point, rotated by exp(w)
    const Eigen::Vector3d Xc = v.Rc * (R0_ * q + t) + v.tc;  // in the observing camera
    const double z = std::max(Xc[2], kMinDepthMm);
    const double u = Xc[0] / z, vv = Xc[1] / z;
    const double s = o.sqrt_weight * v.sqrt_w * v.f;
    residuals[2 * k] = s * (u - o.x[0]);
    residuals[2 * k + 1] = s * (vv - o.x[1]);
    if (!jacobian) continue;
    // d(u, v)/dXc for the pinhole projection.
    Eigen::Matrix<double, 2, 3> dproj;
    dproj << 1.0 / z, 0.0, -u / z, 0.0, 1.0 / z, -vv / z;
    dproj *= s;
    const Eigen::Matrix3d RcR0 = v.Rc * R0_;
    Eigen::Matrix3d qx;  // [q]x
    qx << 0, -q[2], q[1], q[2], 0, -q[0], -q[1], q[0], 0;
    const Eigen::Matrix<double, 2, 3> d_w = dproj * (RcR0 * (-qx * Jl));
    const Eigen::Matrix<double, 2, 3> d_t = dproj * v.Rc;
    for (int c = 0; c < 3; ++c) {
      jacobian[2 * k + c * rows] = d_w(0, c);
      jacobian[2 * k + 1 + c * rows] = d_w(1, c);
      jacobian[2 * k + (c + 3) * rows] = d_t(0, c);
      jacobian[2 * k + 1 + (c + 3) * rows] = d_t(1, c);
    }
  }
  return true;
}

}  // namespace gazeflow
