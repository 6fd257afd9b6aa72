// Synthetic bundle-adjustment scenes shared by tests/engine/ba and perf/bench_ba.cc: a face of
// points on a head cylinder seen by the converged test rig at keyframes over yaw -60..60 deg and
// pitch -20..20 deg, each point observed only where it faces the camera; then the keyframe poses
// and points perturbed and the pixels noised, as a tracker would hand them to BA.
#pragma once
#include <cmath>
#include <cstdint>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "engine/ba/bundle_adjuster.h"
#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"
#include "tests/engine/pose/synthetic_face.h"
#include "tests/engine/test_rig.h"

namespace gazeflow::testing {

// BaPoint::id of the scene's first point (ids differ from indices, as in a real model).
constexpr int kFirstPointId = 100;

struct BaSceneOptions {
  int num_points = 80;     // columns x rows on the cylinder, rounded to whole rows of 10
  int num_keyframes = 15;  // keyframe 0 is the fixed creation keyframe (frontal)
  bool distortion = true;  // converged_test_rig(distortion)
  double rotation_perturbation_min_deg = 1.0;  // each free keyframe: random axis, angle
  double rotation_perturbation_max_deg = 3.0;  //   uniform in [min, max]
  double translation_perturbation_mm = 5.0;    // random direction, this length
  double point_sigma_mm = 1.5;                 // Gaussian per coordinate
  double noise_px = 0.2;                       // Gaussian per pixel coordinate
  double outlier_ratio = 0.0;                  // fraction of observations moved by outlier_px
  double outlier_px = 20.0;
  // A point faces a camera when its surface normal is within this angle of the line of sight.
  double max_view_angle_deg = 70.0;
  uint32_t seed = 1;
};

struct BaScene {
  BaProblem problem;                       // perturbed initial values and noisy observations
  std::vector<BaPoint> true_points;        // same order as problem.points
  std::vector<BaKeyframe> true_keyframes;  // same order as problem.keyframes
  std::vector<char> outlier;               // per observation: 1 for a gross outlier
};

// Head cylinder of radius 80 mm around the model's vertical axis, the face looking along -z at
// creation (model frame = creation right-camera frame, translated), azimuths -110..110 deg so the
// sides only show at wide yaw, plus a 25 mm nose bump. Returns points and outward normals.
inline void ba_face(int num_points, std::vector<cv::Vec3d>* X, std::vector<cv::Vec3d>* normal) {
  constexpr int kColumns = 10;
  const int rows = std::max(1, num_points / kColumns);
  for (int row = 0; row < rows; ++row) {
    const double y = rows == 1 ? 0.0 : -70.0 + 140.0 * row / (rows - 1);
    for (int col = 0; col < kColumns; ++col) {
      const double a = (-110.0 + 220.0 * col / (kColumns - 1)) * kPi / 180.0;
      const double x = 80.0 * std::sin(a);
      const double bump = 25.0 * std::exp(-(x * x + y * y) / (2.0 * 20.0 * 20.0));
      X->emplace_back(x, y, -80.0 * std::cos(a) - bump);
      normal->emplace_back(std::sin(a), 0.0, -std::cos(a));
    }
  }
}

inline Pose ba_keyframe_pose(int k, int num_keyframes) {
  if (k == 0) return {cv::Matx33d::eye(), cv::Vec3d(0, 0, 750)};  // creation: frontal
  const int n = num_keyframes - 1;
  const double yaw = n == 1 ? 0.0 : -60.0 + 120.0 * (k - 1) / (n - 1);
  const double pitch = 20.0 * ((k % 3) - 1);
  const double roll = 5.0 * std::sin(1.7 * k);
  return {rotation_from_ypr({yaw, pitch, roll}),
          cv::Vec3d(15.0 * std::sin(0.9 * k), 10.0 * std::cos(1.3 * k),
                    750.0 + 30.0 * std::sin(0.5 * k))};
}

inline cv::Vec3d random_unit(std::mt19937& rng) {
  cv::Vec3d v(gaussian(rng), gaussian(rng), gaussian(rng));
  return v / cv::norm(v);
}

inline BaScene make_ba_scene(const BaSceneOptions& o) {
  BaScene s;
  s.problem.rig = converged_test_rig(o.distortion);
  const StereoRig& rig = s.problem.rig;
  std::mt19937 rng(o.seed);

  std::vector<cv::Vec3d> X, normal;
  ba_face(o.num_points, &X, &normal);
  for (size_t i = 0; i < X.size(); ++i) {
    s.true_points.push_back({static_cast<int>(kFirstPointId + i), X[i], false});
    cv::Vec3d noisy = X[i];
    for (int c = 0; c < 3; ++c) noisy[c] += o.point_sigma_mm * gaussian(rng);
    s.problem.points.push_back({static_cast<int>(kFirstPointId + i), noisy, false});
  }
  for (int k = 0; k < o.num_keyframes; ++k) {
    const Pose truth = ba_keyframe_pose(k, o.num_keyframes);
    s.true_keyframes.push_back({k, truth, k == 0});
    Pose start = truth;
    if (k != 0) {
      const double angle =
          uniform(rng, o.rotation_perturbation_min_deg, o.rotation_perturbation_max_deg);
      cv::Matx33d dR;
      cv::Rodrigues(random_unit(rng) * (angle * kPi / 180.0), dR);
      start.R = dR * truth.R;
      start.t = truth.t + o.translation_perturbation_mm * random_unit(rng);
    }
    s.problem.keyframes.push_back({k, start, k == 0});
  }

  const double cos_max = std::cos(o.max_view_angle_deg * kPi / 180.0);
  for (int k = 0; k < o.num_keyframes; ++k) {
    const Pose& P = s.true_keyframes[k].right_from_model;
    for (size_t i = 0; i < X.size(); ++i) {
      for (Camera cam : {Camera::kRight, Camera::kLeft}) {
        const cv::Vec3d X_right = P.apply(X[i]);
        const cv::Vec3d X_cam = to_camera_frame(rig, cam, X_right);
        const cv::Vec3d n_cam =
            (cam == Camera::kRight ? cv::Matx33d::eye() : rig.R) * (P.R * normal[i]);
        if (n_cam.dot(-X_cam) / cv::norm(X_cam) < cos_max) continue;  // faces away
        cv::Point2d px;
        if (!project(rig, cam, X_right, &px)) continue;
        if (px.x < 0 || px.y < 0 || px.x > rig.image_width - 1 || px.y > rig.image_height - 1)
          continue;
        px.x += o.noise_px * gaussian(rng);
        px.y += o.noise_px * gaussian(rng);
        s.problem.observations.push_back({s.true_points[i].id, k, cam, px});
      }
    }
  }
  const int n = static_cast<int>(s.problem.observations.size());
  s.outlier.assign(n, 0);
  const int n_out = static_cast<int>(std::lround(o.outlier_ratio * n));
  for (int m = 0; m < n_out;) {
    const int j = static_cast<int>(rng() % static_cast<uint32_t>(n));
    if (s.outlier[j]) continue;
    s.outlier[j] = 1;
    const double a = uniform(rng, 0, 2 * kPi);
    s.problem.observations[j].pixel +=
        cv::Point2d(o.outlier_px * std::cos(a), o.outlier_px * std::sin(a));
    ++m;
  }
  return s;
}

// Accuracy of a solution against the scene's truth.
struct BaErrors {
  double max_rotation_deg = 0;  // over the keyframes
  double rms_rotation_deg = 0;
  double max_translation_mm = 0;
  double max_point_mm = 0;  // over the points
  double rms_point_mm = 0;
};

// Number of observations of each point of the scene, same order as problem.points.
inline std::vector<int> observations_per_point(const BaScene& scene) {
  std::vector<int> n(scene.problem.points.size(), 0);
  for (const BaObservation& o : scene.problem.observations) ++n[o.point_id - kFirstPointId];
  return n;
}

// Errors over all keyframes and over the points with at least min_point_observations
// observations (all points by default).
inline BaErrors ba_errors(const BaScene& scene, const std::vector<BaPoint>& points,
                          const std::vector<BaKeyframe>& keyframes,
                          int min_point_observations = 0) {
  BaErrors e;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    const Pose& a = keyframes[k].right_from_model;
    const Pose& b = scene.true_keyframes[k].right_from_model;
    // Angle from the rotation vector of a b^T (acos of the trace loses digits near 0).
    cv::Vec3d w;
    cv::Rodrigues(a.R * b.R.t(), w);
    const double deg = cv::norm(w) * 180.0 / kPi;
    e.max_rotation_deg = std::max(e.max_rotation_deg, deg);
    e.rms_rotation_deg += deg * deg;
    e.max_translation_mm = std::max(e.max_translation_mm, cv::norm(a.t - b.t));
  }
  const std::vector<int> n_obs = observations_per_point(scene);
  int n_points = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (n_obs[i] < min_point_observations) continue;
    const double d = cv::norm(points[i].X_model - scene.true_points[i].X_model);
    e.max_point_mm = std::max(e.max_point_mm, d);
    e.rms_point_mm += d * d;
    ++n_points;
  }
  e.rms_rotation_deg = std::sqrt(e.rms_rotation_deg / std::max<size_t>(1, keyframes.size()));
  e.rms_point_mm = std::sqrt(e.rms_point_mm / std::max(1, n_points));
  return e;
}

}  // namespace gazeflow::testing
