// RANSAC fit of the vertical face cylinder to triangulated feature points (thesis §4.2.1,
// eq. 4.13-4.16): 7-point samples, a small inlier threshold so the nose is an outlier,
// then a least-squares fit on all inliers.
#pragma once
#include <opencv2/core.hpp>
#include <random>
#include <span>
#include <vector>

#include "engine/model/cylinder.h"
#include "base/status.h"

namespace gazeflow {

struct CylinderFitOptions {
  // h_Cyl_RANSAC of eq. 4.15, mm: |E_k| below it is an inlier. Small enough that nose
  // points (15-30 mm in front of the cheek surface) fall out.
  double inlier_threshold_mm = 4.0;
  // Points per RANSAC sample (the thesis draws seven, §4.2.1).
  int sample_size = 7;
  // Iterations at most; fewer when the adaptive bound for `confidence` is reached.
  int max_iterations = 1000;
  double confidence = 0.999;
  // Samples whose cylinder falls outside this radius range are degenerate (near-straight
  // or tightly curled point sets) and are skipped; a head is about 70-100 mm in radius.
  double min_radius_mm = 40;
  double max_radius_mm = 200;
  // Final fit (eq. 4.16) repeated on the re-computed inlier set until it is stable.
  int refine_rounds = 3;

  Status Check() const;
};

struct CylinderFitResult {
  Cylinder cylinder;          // θ_o = (x_o, z_o, r_o), eq. 4.16
  std::vector<bool> inliers;  // per input point, eq. 4.15 at θ_o
  int n_inliers = 0;
  int iterations = 0;  // RANSAC iterations run
  double rms_mm = 0;   // RMS of E_k over the inliers
};

// Fits the cylinder to `points` (camera frame, mm). The face is seen from the front, so a
// sample whose axis lies in front of its points (z_axis below their mean z) is rejected.
// Fails with a message when there are fewer points than a sample or no sample gives a
// plausible cylinder. The same rng state gives the same result.
Status fit_vertical_cylinder(std::span<const cv::Vec3d> points, const CylinderFitOptions& options,
                             std::mt19937& rng, CylinderFitResult* result);

// Building blocks, exposed for tests and reuse.
// Algebraic (Kasa) circle fit in the x-z plane: the initial guess of the geometric fit.
// False for fewer than 3 points or collinear ones.
bool fit_circle_algebraic(std::span<const cv::Vec3d> points, Cylinder* cylinder);
// Geometric least squares min sum E_k^2 (eq. 4.13 / 4.16) from `cylinder` as the start,
// Levenberg-Marquardt on (x, z, r). False if it did not produce a finite result.
bool fit_circle_geometric(std::span<const cv::Vec3d> points, Cylinder* cylinder);

}  // namespace gazeflow
