// The reprojection residual of eq. 5.15 as a ceres::TinySolver functor with an analytic Jacobian.
//
// Parameters: a 6-vector (w, dt) perturbing a reference pose,
// ref_from_model = {R0 exp([w]x), t0 + dt}; residuals in pixels, two per observation.
#pragma once
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/pose/pose.h"

namespace gazeflow {

// One camera seeing the model: cam_from_ref is identity for the reference (right) camera and
// left_from_right(rig) for the left one; mask (optional) selects the observations used.
struct PoseView {
  Pose cam_from_ref;
  double focal_px = 1.0;
  const std::vector<cv::Point3d>* model_points = nullptr;
  const std::vector<cv::Point2d>* normalized_points = nullptr;
  const std::vector<char>* mask = nullptr;
  // Relative weight of this view's observations (a camera trusted less, e.g. one tracking
  // with textures captured far from its current view).
  double weight = 1.0;
};

class ReprojectionCost {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = 6 };

  struct Observation {
    Eigen::Vector3d X;  // model point
    Eigen::Vector2d x;  // normalized image point
    int view = 0;
    double sqrt_weight = 1.0;  // IRLS weight (robust refinement), 1 for plain least squares
  };

  ReprojectionCost(const std::vector<PoseView>& views, const Pose& ref_from_model0);

  int NumResiduals() const { return 2 * static_cast<int>(obs_.size()); }
  int num_observations() const { return static_cast<int>(obs_.size()); }
  std::vector<Observation>& observations() { return obs_; }
  const std::vector<Observation>& observations() const { return obs_; }

  // Residuals f * (proj(X_cam) - x) per observation; jacobian column-major (2n x 6), may be null.
  bool operator()(const double* parameters, double* residuals, double* jacobian) const;

  // sqrt of a view's weight: residuals are scaled by it.
  double view_sqrt_weight(int view) const { return views_[view].sqrt_w; }
  // The pose for a parameter vector (what the solver's minimiser means).
  Pose pose_at(const Eigen::Matrix<double, 6, 1>& parameters) const;

 private:
  struct ViewData {
    Eigen::Matrix3d Rc;
    Eigen::Vector3d tc;
    double f;
    double sqrt_w;
  };
  std::vector<ViewData> views_;
  std::vector<Observation> obs_;
  Eigen::Matrix3d R0_;
  Eigen::Vector3d t0_;
};

}  // namespace gazeflow
