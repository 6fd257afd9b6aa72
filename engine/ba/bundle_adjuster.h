// Bundle adjustment of the face model (thesis §5.4.2, eq. 5.20-5.21): refines the model points
// and the keyframe poses against their stereo observations, off the frame path.
//
//   BaOptions options;                       // defaults below
//   std::unique_ptr<BundleAdjuster> ba;
//   Status st = make_ceres_bundle_adjuster(options, &ba);   // checks the options
//   BaResult result;
//   if (st.ok()) st = ba->solve(problem, &result);           // checks the problem
//   // apply result.points / result.keyframes unless result.termination == kFailed;
//   // stop scheduling BA once result.max_*_correction stay small (§5.4.2).
//
// The interface knows nothing about Ceres (COLMAP's BundleAdjuster shape); the Ceres backend
// lives in bundle_adjuster_ceres.cc.
#pragma once
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/geometry/projection.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/pose/pose.h"

namespace gazeflow {

// ---------------------------------------------------------------------------------------------
// The problem: eq. 5.20's P_k (keyframe poses), X_k (model points) and x_k (observations).

struct BaPoint {
  int id = -1;                 // unique within the problem (FaceModel's Feature::id)
  cv::Vec3d X_model{0, 0, 0};  // X_i in the model frame, mm
  bool fixed = false;          // held constant; its observations still constrain the poses
};

struct BaKeyframe {
  int id = -1;            // unique within the problem (FaceModel's Keyframe::id)
  Pose right_from_model;  // P_{t_k}: X_right = R * X_model + t; R must be a rotation
  bool fixed = false;     // held constant: the creation keyframe fixes the gauge
};

struct BaObservation {
  int point_id = -1;
  int keyframe_id = -1;
  Camera camera = Camera::kRight;
  cv::Point2d pixel;  // x_{i,t_k}^{r,l}: distorted pixel, as measured in that camera's image
};

struct BaProblem {
  StereoRig rig;  // calibrated, held constant: the baseline fixes the scale
  std::vector<BaPoint> points;
  std::vector<BaKeyframe> keyframes;  // at least one fixed (the model frame's gauge)
  std::vector<BaObservation> observations;
};

// ---------------------------------------------------------------------------------------------
// Options.

enum class BaLoss {
  kTrivial,  // plain least squares: a single gross mismatch pulls the model
  kHuber,    // quadratic up to loss_scale_px, linear beyond
  kCauchy,   // log(1 + (r / loss_scale_px)^2): gross outliers have almost no influence
};

enum class BaLinearSolver {
  kDenseSchur,   // eliminate the points, dense Cholesky on the 6K x 6K pose system (K < ~100)
  kSparseSchur,  // the same with a sparse factorisation (Eigen), for many keyframes
};

struct BaOptions {
  // Robust loss on the reprojection distance of each observation.
  BaLoss loss = BaLoss::kHuber;
  // Where the loss stops being quadratic, px: ~3-5x the tracking noise (0.2-0.3 px), so inliers
  // are plain least squares and mismatches of several px lose their pull.
  double loss_scale_px = 1.0;
  // Levenberg-Marquardt iterations at most; a warm-started BA converges in well under 20.
  int max_iterations = 50;
  // Stop when the relative cost decrease of an iteration falls below this (eq. 5.21's "until the
  // re-projection error falls below a threshold", expressed scale-free).
  double function_tolerance = 1e-8;
  // Stop when the max-norm of the gradient falls below this (relative to its initial value).
  double gradient_tolerance = 1e-10;
  // Stop when the relative parameter step falls below this.
  double parameter_tolerance = 1e-10;
  // Factorisation of the reduced (Schur complement) pose system; dense suits tens of
  // keyframes and ~100-200 points.
  BaLinearSolver linear_solver = BaLinearSolver::kDenseSchur;
  // Threads for the Jacobian and the Schur complement. Keep 1: with one thread the result is
  // bit-identical run to run; with more, floating-point sums are accumulated in a timing-
  // dependent order and the last bits vary.
  int num_threads = 1;
  // A free point enters the problem only when it has at least this many observations (camera
  // images; a stereo keyframe gives two). Fewer cannot fix its 3 coordinates, so it is left out:
  // returned unchanged, its observations unused (their residuals are still reported). Fixed
  // points always contribute their observations.
  int min_observations_per_point = 2;
  // A free keyframe is optimised only when it has at least this many used observations (6 pose
  // unknowns, 2 residuals each); with fewer it is held constant and returned unchanged.
  int min_observations_per_keyframe = 3;

  Status Check() const;
};

// ---------------------------------------------------------------------------------------------
// The result.

enum class BaTermination {
  kConverged,      // a tolerance was met
  kMaxIterations,  // max_iterations ran out first; the result is still an improvement
  kFailed,         // numerical failure: points and keyframes are the inputs, unchanged
};
const char* to_string(BaTermination termination);

struct BaResult {
  std::vector<BaPoint> points;           // same order and ids as BaProblem::points
  std::vector<BaKeyframe> keyframes;     // same order and ids as BaProblem::keyframes
  std::vector<char> point_optimised;     // 1 where the point was free and in the problem
  std::vector<char> keyframe_optimised;  // 1 where the keyframe was free and in the problem
  // Per observation, same order as BaProblem::observations: the final reprojection distance in
  // that camera's distorted image, px (to flag outliers), and 1 if it entered the problem.
  std::vector<double> residual_px;
  std::vector<char> observation_used;
  // RMS of the reprojection distance over the used observations, px, before and after.
  double initial_rms_px = 0;
  double final_rms_px = 0;
  int num_observations_used = 0;
  int iterations = 0;  // LM iterations run
  BaTermination termination = BaTermination::kFailed;
  std::string message;  // the solver's reason for stopping
  // How much the model moved (§5.4.2: BA stops once the model has stopped changing):
  double max_point_correction_mm = 0;        // max |X_final - X_initial| over the points
  int max_point_correction_id = -1;          // BaPoint::id of that point; -1 when none moved
  double max_rotation_correction_deg = 0;    // max angle(R_final R_initial^T) over keyframes
  double max_translation_correction_mm = 0;  // max |t_final - t_initial| over keyframes
};

// ---------------------------------------------------------------------------------------------
// The interface.

class BundleAdjuster {
 public:
  virtual ~BundleAdjuster();
  // Validates `problem` (an error names the offending id or value; nothing is solved then) and
  // minimises eq. 5.21 over the free points and keyframes. A numerical failure is data
  // (termination kFailed), not an error.
  virtual Status solve(const BaProblem& problem, BaResult* result) = 0;
};

// The Ceres backend. Returns an error, and leaves *out empty, when the options are invalid or
// ask for what this Ceres build lacks (a sparse library). A Status rather than a null pointer so
// the caller learns why (the house Create() style).
Status make_ceres_bundle_adjuster(const BaOptions& options, std::unique_ptr<BundleAdjuster>* out);

}  // namespace gazeflow
