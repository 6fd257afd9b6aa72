// POSIT [Dementhon 95] with the model centroid as reference point: the reference's image is an
// unknown of the linear system instead of one of the points, so no point is privileged.
#include "engine/pose/posit.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace gazeflow {

Status PositOptions::Check() const {
  auto fail = [](const char* what) { return Status::Error(std::string("PositOptions: ") + what); };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(epsilon_tolerance > 0)) return fail("epsilon_tolerance must be > 0");
  if (!(min_thickness_ratio >= 0 && min_thickness_ratio < 1))
    return fail("min_thickness_ratio must be in [0, 1)");
  return Status::Ok();
}

bool posit(const std::vector<cv::Point3d>& model_points,
           const std::vector<cv::Point2d>& normalized_points, const PositOptions& options,
           Pose* cam_from_model, PositSummary* summary) {
  const int n = static_cast<int>(model_points.size());
  if (n < 4 || normalized_points.size() != model_points.size()) return false;

  // Centre the model: P_i = M_i - c keeps the 4x4 system well conditioned.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& m : model_points) c += Eigen::Vector3d(m.x, m.y, m.z);
  c /= n;
  std::vector<Eigen::Vector3d> P(n);
  Eigen::Matrix4d AtA = Eigen::Matrix4d::Zero();  // A = [P_i^T 1] stacked
  for (int i = 0; i < n; ++i) {
    P[i] = Eigen::Vector3d(model_points[i].x, model_points[i].y, model_points[i].z) - c;
    const Eigen::Vector4d a(P[i][0], P[i][1], P[i][2], 1.0);
    AtA += a * a.transpose();
  }
  // The scatter of the centred points is the top-left block of A^T A.
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(AtA.topLeftCorner<3, 3>(),
                                                     Eigen::EigenvaluesOnly)
          .eigenvalues();
  if (!(ev[2] > 0) || std::sqrt(std::max(ev[0], 0.0) / ev[2]) < options.min_thickness_ratio)
    return false;
  // Least-squares solver of A [I; x0] = x (1 + eps): columns b_i of B = (A^T A)^-1 A^T.
  const Eigen::Matrix4d AtA_inv = AtA.inverse();
  std::vector<Eigen::Vector4d> b(n);
  for (int i = 0; i < n; ++i) b[i] = AtA_inv * Eigen::Vector4d(P[i][0], P[i][1], P[i][2], 1.0);

  std::vector<double> eps(n, 0.0);
  Eigen::Vector3d r1 = Eigen::Vector3d::UnitX(), r2 = Eigen::Vector3d::UnitY();
  Eigen::Vector3d r3 = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d t = Eigen::Vector3d::UnitZ();
  PositSummary s;
  for (s.iterations = 1; s.iterations <= options.max_iterations; ++s.iterations) {
    // Scaled orthographic projection of the model corrected by (1 + eps_i):
    // x_i (1 + eps_i) = s r1 . P_i + s t_x, with s = 1 / t_z (the same for y).
    Eigen::Vector4d I = Eigen::Vector4d::Zero(), J = Eigen::Vector4d::Zero();
    for (int i = 0; i < n; ++i) {
      I += b[i] * (normalized_points[i].x * (1.0 + eps[i]));
      J += b[i] * (normalized_points[i].y * (1.0 + eps[i]));
    }
    const double ni = I.head<3>().norm(), nj = J.head<3>().norm();
    if (!(ni > 0) || !(nj > 0) || !std::isfinite(ni) || !std::isfinite(nj)) return false;
    const double scale = std::sqrt(ni * nj);
    r1 = I.head<3>() / ni;
    r2 = J.head<3>() / nj;
    r3 = r1.cross(r2);
    const double n3 = r3.norm();
    if (!(n3 > 0)) return false;
    r3 /= n3;
    t = Eigen::Vector3d(I[3], J[3], 1.0) / scale;
    // Perspective correction for the next round: eps_i = r3 . P_i / t_z.
    double change = 0;
    for (int i = 0; i < n; ++i) {
      const double e = r3.dot(P[i]) / t[2];
      change = std::max(change, std::abs(e - eps[i]));
      eps[i] = e;
    }
    if (change < options.epsilon_tolerance) {
      s.converged = true;
      break;
    }
  }
  // Rows r1, r2 are only nearly orthogonal under noise: take the nearest rotation.
  Eigen::Matrix3d M;
  M.row(0) = r1;
  M.row(1) = r2;
  M.row(2) = r3;
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU();
  if ((U * svd.matrixV().transpose()).determinant() < 0) U.col(2) = -U.col(2);
  const Eigen::Matrix3d R = U * svd.matrixV().transpose();
  if (s.iterations > options.max_iterations) s.iterations = options.max_iterations;
  if (!R.allFinite() || !t.allFinite()) return false;
  // Back to the model frame: X_cam = R (M - c) + t  =>  t_model = t - R c.
  const Eigen::Vector3d tm = t - R * c;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) cam_from_model->R(r, k) = R(r, k);
  cam_from_model->t = {tm[0], tm[1], tm[2]};
  if (summary) *summary = s;
  return true;
}

}  // namespace gazeflow
