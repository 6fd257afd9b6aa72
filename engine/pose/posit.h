// POSIT, DeMenthon & Davis' pose from a scaled-orthographic approximation refined by iteration
// (§5.3.1, eq. 5.12-5.13, [Dementhon 95]).
//
// Written here because OpenCV dropped cvPOSIT together with its C API in 4.x.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "engine/pose/pose.h"

namespace gazeflow {

struct PositOptions {
  // Scaled-orthographic refinements at most; convergence is linear with rate about
  // (object depth / distance), ~0.1 for a face at 750 mm.
  int max_iterations = 100;
  // Stop when no perspective correction term eps_i = r3 . P_i / t_z moves by more than this.
  double epsilon_tolerance = 1e-12;
  // Points whose spread across their weakest direction, relative to the strongest, is below
  // this are treated as coplanar (this implementation needs a non-coplanar cloud).
  double min_thickness_ratio = 1e-3;

  Status Check() const;
};

struct PositSummary {
  int iterations = 0;
  bool converged = false;  // false: max_iterations reached (the pose is still returned)
};

// cam_from_model from >= 4 non-coplanar model points (mm) and their undistorted normalized
// image points. Returns false for too few or coplanar points, or a degenerate projection.
bool posit(const std::vector<cv::Point3d>& model_points,
           const std::vector<cv::Point2d>& normalized_points, const PositOptions& options,
           Pose* cam_from_model, PositSummary* summary = nullptr);

}  // namespace gazeflow
