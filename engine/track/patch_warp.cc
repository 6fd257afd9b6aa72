// §5.1.1 affine warp from three points of the feature's tangent plane.
#include "engine/track/patch_warp.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace {

constexpr double kPlaneStepMm = 8.0;  // tangent offsets: about the texture's half size on the face

bool project_three(const StereoRig& rig, Camera cam, const Pose& pose, const cv::Vec3d* X,
                   cv::Point2d* px) {
  for (int i = 0; i < 3; ++i)
    if (!project(rig, cam, pose.apply(X[i]), &px[i])) return false;
  return true;
}

}  // namespace

bool texture_warp(const StereoRig& rig, const cv::Vec3d& X, const cv::Vec3d& n_model,
                  Camera src_camera, const Pose& src_pose, Camera dst_camera,
                  const Pose& dst_pose, cv::Matx22d* A) {
  const double nn = cv::norm(n_model);
  if (nn < 1e-9) return false;
  const cv::Vec3d n = n_model / nn;
  // Tangent directions: horizontal across the face and the one orthogonal to it.
  cv::Vec3d u = cv::Vec3d(0, 1, 0).cross(n);
  if (cv::norm(u) < 1e-6) u = cv::Vec3d(1, 0, 0);
  u /= cv::norm(u);
  const cv::Vec3d v = n.cross(u);
  const cv::Vec3d P[3] = {X, X + kPlaneStepMm * u, X + kPlaneStepMm * v};
  cv::Point2d a[3], b[3];
  if (!project_three(rig, src_camera, src_pose, P, a) ||
      !project_three(rig, dst_camera, dst_pose, P, b))
    return false;
  // eq. 5.5 with the translation removed: A [db1 db2] = [da1 da2].
  const cv::Matx22d D(b[1].x - b[0].x, b[2].x - b[0].x, b[1].y - b[0].y, b[2].y - b[0].y);
  const cv::Matx22d S(a[1].x - a[0].x, a[2].x - a[0].x, a[1].y - a[0].y, a[2].y - a[0].y);
  const double det = cv::determinant(D);
  // A plane seen almost edge-on (or flipped) cannot be warped meaningfully.
  if (std::abs(det) < 1e-3 * std::abs(cv::determinant(S)) || det * cv::determinant(S) <= 0) return false;
  *A = S * D.inv();
  return true;
}

void warp_texture(const cv::Mat& src, const cv::Matx22d& A, cv::Mat* dst) {
  const double cx = (src.cols - 1) / 2.0, cy = (src.rows - 1) / 2.0;
  // Inverse map: src = A (x' - c) + c.
  const cv::Matx23d M(A(0, 0), A(0, 1), cx - A(0, 0) * cx - A(0, 1) * cy,
                      A(1, 0), A(1, 1), cy - A(1, 0) * cx - A(1, 1) * cy);
  cv::warpAffine(src, *dst, M, src.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
}

double warp_strength(const cv::Matx22d& A) {
  return std::max({std::abs(A(0, 0) - 1), std::abs(A(1, 1) - 1), std::abs(A(0, 1)),
                   std::abs(A(1, 0))});
}

}  // namespace gazeflow
