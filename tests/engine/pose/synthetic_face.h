// Synthetic pose fixtures shared by the pose tests and perf/bench_pose.cc.
//
// A face-like cloud (half-cylinder r = 80 mm with a nose bump), a converged rig (200 mm, 15 deg),
// noisy and outlier-corrupted projections with the truth mask, the first-order pose covariance.
#pragma once
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include "engine/geometry/rotation.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/pose/camera_points.h"
#include "engine/pose/pose.h"
#include "engine/pose/pose_estimator.h"
#include "engine/pose/reprojection_cost.h"

namespace gazeflow::testing {

constexpr double kFocalPx = 1400.0;
constexpr double kPi = 3.14159265358979323846;

// 6 x 5 grid on the front half of a vertical cylinder (model origin on its axis, the face
// looking along -z, towards the camera) plus a Gaussian nose bump of 25 mm.
inline std::vector<cv::Point3d> face_points() {
  std::vector<cv::Point3d> pts;
  for (int row = 0; row < 5; ++row) {
    const double y = -60.0 + 30.0 * row;
    for (int col = 0; col < 6; ++col) {
      const double th = (-70.0 + 28.0 * col) * kPi / 180.0;
      const double x = 80.0 * std::sin(th);
      const double bump = 25.0 * std::exp(-(x * x + y * y) / (2.0 * 20.0 * 20.0));
      pts.emplace_back(x, y, -80.0 * std::cos(th) - bump);
    }
  }
  return pts;
}

inline CameraIntrinsics camera_intrinsics() {
  CameraIntrinsics c;
  c.K = cv::Matx33d(kFocalPx, 0, 640, 0, kFocalPx, 480, 0, 0, 1);
  return c;
}

// Left camera 200 mm to the right camera's left (x = -200), toed in by 15 deg so that both
// optical axes cross ~750 mm in front of the rig.
inline StereoRig converged_rig() {
  StereoRig rig;
  rig.image_width = 1280;
  rig.image_height = 960;
  rig.right = camera_intrinsics();
  rig.left = camera_intrinsics();
  const double a = 15.0 * kPi / 180.0;
  rig.R = cv::Matx33d(std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a));
  rig.T = rig.R * cv::Vec3d(200.0, 0, 0);  // X_left = R (X_right - C_left), C_left = (-200,0,0)
  return rig;
}

inline Pose head_pose(double yaw, double pitch, double roll, cv::Vec3d t = {-100, 0, 750}) {
  return {rotation_from_ypr({yaw, pitch, roll}), t};
}

// Portable normal deviate (Box-Muller on the raw engine output).
inline double gaussian(std::mt19937& rng) {
  const double u1 = (static_cast<double>(rng()) + 1.0) / 4294967297.0;
  const double u2 = static_cast<double>(rng()) / 4294967296.0;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}
inline double uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
}

struct SyntheticView {
  CameraObservations obs;             // normalized points, what the estimators take
  std::vector<cv::Point2d> pixels;    // the same points in pixels
  std::vector<char> truth_inlier;     // 0 for the gross outliers
};

// Projects the model with cam_from_model, adds noise_px Gaussian noise to every point and
// moves round(outlier_ratio * n) random points by 20-60 px in a random direction.
inline SyntheticView make_view(const std::vector<cv::Point3d>& model, const Pose& cam_from_model,
                               const CameraIntrinsics& K, double noise_px, double outlier_ratio,
                               std::mt19937& rng) {
  SyntheticView v;
  const int n = static_cast<int>(model.size());
  v.truth_inlier.assign(n, 1);
  const int n_out = static_cast<int>(std::lround(outlier_ratio * n));
  std::vector<int> idx(n);
  for (int i = 0; i < n; ++i) idx[i] = i;
  for (int k = 0; k < n_out; ++k) {
    const int j = k + static_cast<int>(rng() % static_cast<uint32_t>(n - k));
    std::swap(idx[k], idx[j]);
    v.truth_inlier[idx[k]] = 0;
  }
  for (int i = 0; i < n; ++i) {
    cv::Point2d x;
    project_normalized(cam_from_model, model[i], &x);
    cv::Point2d px(K.K(0, 0) * x.x + K.K(0, 2), K.K(1, 1) * x.y + K.K(1, 2));
    px.x += noise_px * gaussian(rng);
    px.y += noise_px * gaussian(rng);
    if (!v.truth_inlier[i]) {
      const double a = uniform(rng, 0, 2 * kPi), r = uniform(rng, 20, 60);
      px += cv::Point2d(r * std::cos(a), r * std::sin(a));
    }
    v.pixels.push_back(px);
  }
  v.obs.model_points = model;
  v.obs.normalized_points = normalize_points(v.pixels, K);
  v.obs.focal_px = focal_px(K);
  return v;
}

// First-order covariance of the ML pose under isotropic pixel noise sigma:
// Sigma = sigma^2 (J^T J)^-1, J the pixel Jacobian of ReprojectionCost at the true pose.
// Returns sqrt(trace) of the rotation block (rad) and of the translation block (mm).
struct PoseSigma {
  double rotation_rad = 0;
  double translation_mm = 0;
};
inline PoseSigma pose_sigma(const std::vector<PoseView>& views, const Pose& ref_from_model,
                            double sigma_px) {
  ReprojectionCost cost(views, ref_from_model);
  const int m = cost.NumResiduals();
  Eigen::VectorXd r(m);
  Eigen::MatrixXd J(m, 6);
  const double x[6] = {0, 0, 0, 0, 0, 0};
  cost(x, r.data(), J.data());
  const Eigen::MatrixXd S = sigma_px * sigma_px * (J.transpose() * J).inverse();
  return {std::sqrt(S.block<3, 3>(0, 0).trace()), std::sqrt(S.block<3, 3>(3, 3).trace())};
}

inline double translation_error_mm(const Pose& a, const Pose& b) { return cv::norm(a.t - b.t); }

}  // namespace gazeflow::testing
