// The analytic Jacobian of the LM reprojection residual (eq. 5.15) against central differences,
// and the SO(3) helpers against OpenCV's Rodrigues.
#include "engine/pose/reprojection_cost.h"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "engine/pose/so3.h"
#include "tests/engine/pose/synthetic_face.h"

namespace gazeflow {
namespace {

TEST(So3, ExpMatchesRodrigues) {
  for (const cv::Vec3d& w : {cv::Vec3d(0.3, -0.2, 0.5), cv::Vec3d(1e-6, 2e-6, -1e-6),
                            cv::Vec3d(0, 0, 0), cv::Vec3d(2.0, 0.5, -1.0)}) {
    cv::Matx33d R;
    cv::Rodrigues(w, R);
    EXPECT_LT(cv::norm(so3_exp(w) - R), 1e-12) << w;
  }
}

TEST(So3, LeftJacobianIsTheDerivativeOfExp) {
  const cv::Vec3d p(30, -40, 70);
  for (const cv::Vec3d& w : {cv::Vec3d(0.4, -0.3, 0.2), cv::Vec3d(1e-7, 0, 3e-7)}) {
    const cv::Matx33d analytic = -hat(so3_exp(w) * p) * so3_left_jacobian(w);
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      cv::Vec3d d(0, 0, 0);
      d[c] = h;
      const cv::Vec3d num = (so3_exp(w + d) * p - so3_exp(w - d) * p) / (2 * h);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(analytic(r, c), num[r], 1e-6) << w;
    }
  }
}

TEST(ReprojectionCost, AnalyticJacobianMatchesFiniteDifferences) {
  const StereoRig rig = testing::converged_rig();
  const std::vector<cv::Point3d> model = testing::face_points();
  std::mt19937 rng(5);
  const Pose truth = testing::head_pose(20, -8, 4);
  const auto right = testing::make_view(model, truth, rig.right, 0.5, 0.0, rng);
  const auto left = testing::make_view(model, to_left_camera(truth, rig), rig.left, 0.5, 0.0, rng);
  const std::vector<PoseView> views = {
      {Pose{}, right.obs.focal_px, &right.obs.model_points, &right.obs.normalized_points, nullptr},
      {left_from_right(rig), left.obs.focal_px, &left.obs.model_points,
       &left.obs.normalized_points, nullptr}};
  ReprojectionCost cost(views, testing::head_pose(15, -3, 0, {-90, 10, 720}));
  ASSERT_EQ(cost.NumResiduals(), 4 * static_cast<int>(model.size()));

  const int m = cost.NumResiduals();
  const double x[6] = {0.05, -0.08, 0.03, 4.0, -2.0, 6.0};  // away from zero: J_l matters
  std::vector<double> r(m), J(m * 6), rp(m), rm(m);
  ASSERT_TRUE(cost(x, r.data(), J.data()));
  double max_err = 0, max_val = 0;
  for (int c = 0; c < 6; ++c) {
    const double h = c < 3 ? 1e-7 : 1e-5;
    double xp[6], xm[6];
    std::copy(x, x + 6, xp);
    std::copy(x, x + 6, xm);
    xp[c] += h;
    xm[c] -= h;
    cost(xp, rp.data(), nullptr);
    cost(xm, rm.data(), nullptr);
    for (int k = 0; k < m; ++k) {
      const double num = (rp[k] - rm[k]) / (2 * h);
      max_err = std::max(max_err, std::abs(num - J[k + c * m]));
      max_val = std::max(max_val, std::abs(num));
    }
  }
  EXPECT_LT(max_err, 1e-5 * max_val) << "max |J| = " << max_val;
}

TEST(ReprojectionCost, MaskSelectsObservations) {
  const std::vector<cv::Point3d> model = testing::face_points();
  std::vector<cv::Point2d> x(model.size(), cv::Point2d(0, 0));
  std::vector<char> mask(model.size(), 0);
  mask[3] = mask[7] = mask[20] = 1;
  const std::vector<PoseView> views = {{Pose{}, 1400, &model, &x, &mask}};
  ReprojectionCost cost(views, testing::head_pose(0, 0, 0));
  EXPECT_EQ(cost.num_observations(), 3);
}

}  // namespace
}  // namespace gazeflow
