// Bundle adjustment is the ML estimator under Gaussian pixel noise: its pose and point errors must
// match the first-order covariance sigma^2 (J^T J)^-1 of eq. 5.21 at the truth. This is what
// justifies the accuracy floors of bundle_adjuster_test.cc: they are the information limit of the
// scene, not solver slack.
#include <ceres/covariance.h>
#include <ceres/problem.h>
#include <ceres/rotation.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>

#include "engine/ba/ba_reprojection_error.h"
#include "engine/ba/bundle_adjuster.h"
#include "tests/engine/ba/ba_scene.h"

namespace gazeflow {
namespace {

using testing::BaScene;
using testing::BaSceneOptions;
using testing::make_ba_scene;

constexpr double kNoisePx = 0.2;
constexpr int kTrials = 20;

cv::Vec3d angle_axis(const cv::Matx33d& R) {
  cv::Vec3d w;
  ceres::RotationMatrixToAngleAxis(ceres::RowMajorAdapter3x3(static_cast<const double*>(R.val)),
                                   w.val);
  return w;
}

// Sum over the free keyframes of trace(Cov(angle-axis)) (rad^2) and over the points of
// trace(Cov(X)) (mm^2) at the truth, for unit pixel noise.
struct PredictedVariance {
  double rotation_rad2 = 0;
  double point_mm2 = 0;
};

PredictedVariance predicted_variance(const BaScene& noiseless) {
  const BaProblem& p = noiseless.problem;
  std::vector<std::array<double, 6>> poses(noiseless.true_keyframes.size());
  for (size_t k = 0; k < poses.size(); ++k) {
    const Pose& P = noiseless.true_keyframes[k].right_from_model;
    ceres::RotationMatrixToAngleAxis(ceres::RowMajorAdapter3x3(P.R.val), poses[k].data());
    for (int i = 0; i < 3; ++i) poses[k][3 + i] = P.t[i];
  }
  std::vector<std::array<double, 3>> points(noiseless.true_points.size());
  for (size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) points[i][c] = noiseless.true_points[i].X_model[c];
  ceres::Problem problem;
  for (const BaObservation& o : p.observations) {
    const CameraIntrinsics& cam = intrinsics(p.rig, o.camera);
    const bool left = o.camera == Camera::kLeft;
    problem.AddResidualBlock(BaReprojectionError::Create(undistort_to_normalized(cam, o.pixel),
                                                         cam.K, left ? p.rig.R : cv::Matx33d::eye(),
                                                         left ? p.rig.T : cv::Vec3d(0, 0, 0)),
                             nullptr, poses[o.keyframe_id].data(),
                             points[o.point_id - testing::kFirstPointId].data());
  }
  problem.SetParameterBlockConstant(poses[0].data());  // the gauge, as in BA
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::SPARSE_QR;
  options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  ceres::Covariance covariance(options);
  std::vector<std::pair<const double*, const double*>> blocks;
  for (size_t k = 1; k < poses.size(); ++k) blocks.emplace_back(poses[k].data(), poses[k].data());
  for (auto& X : points) blocks.emplace_back(X.data(), X.data());
  EXPECT_TRUE(covariance.Compute(blocks, &problem));
  PredictedVariance v;
  for (size_t k = 1; k < poses.size(); ++k) {
    double C[36];
    covariance.GetCovarianceBlock(poses[k].data(), poses[k].data(), C);
    v.rotation_rad2 += C[0] + C[7] + C[14];
  }
  for (auto& X : points) {
    double C[9];
    covariance.GetCovarianceBlock(X.data(), X.data(), C);
    v.point_mm2 += C[0] + C[4] + C[8];
  }
  return v;
}

// Over kTrials scenes (same geometry, new perturbation and noise each) the mean squared errors
// must be within 25 % of the prediction: the sampling spread of ~1000 squared errors of similar
// size is a few %, the rest is the undistorted-vs-distorted pixel scale and the 1 px Huber loss.
TEST(BundleAdjusterMlBound, ErrorsMatchTheFirstOrderCovariance) {
  BaSceneOptions noiseless;
  noiseless.noise_px = 0;
  noiseless.point_sigma_mm = 0;
  noiseless.rotation_perturbation_min_deg = noiseless.rotation_perturbation_max_deg = 0;
  noiseless.translation_perturbation_mm = 0;
  const PredictedVariance unit = predicted_variance(make_ba_scene(noiseless));
  ASSERT_GT(unit.rotation_rad2, 0);

  std::unique_ptr<BundleAdjuster> ba;
  ASSERT_TRUE(make_ceres_bundle_adjuster({}, &ba).ok());
  double rot2 = 0, point2 = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    BaSceneOptions o;
    o.noise_px = kNoisePx;
    o.seed = 1000 + trial;
    const BaScene s = make_ba_scene(o);
    BaResult r;
    ASSERT_TRUE(ba->solve(s.problem, &r).ok());
    ASSERT_EQ(r.termination, BaTermination::kConverged) << r.message;
    // In the parameterisation the covariance is computed in: angle-axis differences.
    for (size_t k = 1; k < r.keyframes.size(); ++k) {
      const cv::Vec3d d = angle_axis(r.keyframes[k].right_from_model.R) -
                          angle_axis(s.true_keyframes[k].right_from_model.R);
      rot2 += d.dot(d);
    }
    for (size_t i = 0; i < r.points.size(); ++i) {
      const cv::Vec3d d = r.points[i].X_model - s.true_points[i].X_model;
      point2 += d.dot(d);
    }
  }
  const double var = kNoisePx * kNoisePx;
  const double rot_ratio = std::sqrt(rot2 / (kTrials * var * unit.rotation_rad2));
  const double point_ratio = std::sqrt(point2 / (kTrials * var * unit.point_mm2));
  const int n_kf = static_cast<int>(make_ba_scene(noiseless).true_keyframes.size()) - 1;
  std::printf("predicted per keyframe rotation sigma %.5f deg, per point sigma %.5f mm\n",
              std::sqrt(var * unit.rotation_rad2 / n_kf) * 180.0 / testing::kPi,
              std::sqrt(var * unit.point_mm2 / 80));
  std::printf("measured / predicted RMS: rotation %.3f, points %.3f\n", rot_ratio, point_ratio);
  RecordProperty("rotation_rms_over_predicted", std::to_string(rot_ratio));
  RecordProperty("point_rms_over_predicted", std::to_string(point_ratio));
  EXPECT_GT(rot_ratio, 0.75);
  EXPECT_LT(rot_ratio, 1.25);
  EXPECT_GT(point_ratio, 0.75);
  EXPECT_LT(point_ratio, 1.25);
}

}  // namespace
}  // namespace gazeflow
