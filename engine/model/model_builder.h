// Builds the initial face model from triangulated stereo candidates (thesis §4.2.1-4.2.2):
// cylinder RANSAC, model centre m_o (eq. 4.17), distance filter, model frame (eq. 4.18),
// occlusion limits, texture clusters (eq. 4.19) and the creation keyframe.
#pragma once
#include <opencv2/core.hpp>
#include <random>
#include <span>
#include <vector>

#include "engine/geometry/stereo_rig.h"
#include "engine/model/cylinder_fit.h"
#include "engine/model/face_model.h"
#include "base/status.h"

namespace gazeflow {

// One stereo correspondence that survived matching (the X_i of eq. 4.12 with its pixels).
struct ModelCandidate {
  cv::Vec3d X_right{0, 0, 0};  // triangulated, right-camera frame, mm
  cv::Point2d right_px;        // x_i^r on I_0^r
  cv::Point2d left_px;         // x_i^l on I_0^l
  cv::Mat right_patch;         // T_i^(r): CV_8UC1 square around right_px
  cv::Mat left_patch;          // T_i^(l): same size, around left_px
  double reprojection_px = 0;  // TriangulatedPoint::max_error_px()
};

struct ModelBuilderOptions {
  CylinderFitOptions cylinder;  // §4.2.1 RANSAC
  // Candidates reprojecting worse than this (px, either image) are false matches.
  double max_reprojection_px = 2.0;
  // §4.2.1: keep points whose distance d_i to m_o = (x_o, z_o) lies in this range. d_i is
  // taken in the x-z plane (distance to the cylinder axis): m_o has no y yet when the
  // filter runs (y_o, eq. 4.17, is the mean of the points it keeps), and a 3D distance
  // would drop forehead and chin points for their height, not for being off the surface.
  double min_axis_distance_mm = 50;
  double max_axis_distance_mm = 120;
  // §4.2.1: a feature is hidden beyond +- this yaw from its azimuth.
  double occlusion_half_range_deg = 60;
  // §4.1.1: a usable initial model has at least 20 features.
  int min_features = 20;

  Status Check() const;
};

enum class CandidateFate { kKept, kReprojection, kAxisDistance };

struct ModelBuildReport {
  std::vector<CandidateFate> fate;  // per candidate
  std::vector<int> feature_id;      // per candidate: its feature id, -1 if rejected
  CylinderFitResult cylinder;       // the §4.2.1 fit (inliers among the fitted points)
  int n_fitted = 0;                 // candidates that entered the cylinder fit
  int n_kept = 0;                   // N_0
};

// Creates the model at frame `frame`. V0 points from m_o to the midpoint of the two camera
// centres (the driver looks at the rig at creation, §4.1), projected on the x-z plane.
// Feature ids follow candidate order; each cluster holds the right and then the left
// texture (eq. 4.19), and keyframe 0 holds both pixels of every feature. Fails, leaving
// *model untouched, on invalid options or patches, a failed cylinder fit, or fewer than
// min_features kept points (the report is filled as far as the build got).
Status build_face_model(const StereoRig& rig, std::span<const ModelCandidate> candidates, int frame,
                        const ModelBuilderOptions& options, std::mt19937& rng, FaceModel* model,
                        ModelBuildReport* report = nullptr);

}  // namespace gazeflow
