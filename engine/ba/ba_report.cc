// Residual, RMS and correction figures of a bundle-adjustment result (§5.4.2: the caller stops
// BA once the corrections stay small).
#include "engine/ba/ba_report.h"

#include <cmath>
#include <limits>

#include "engine/geometry/rotation.h"

namespace gazeflow {

std::vector<double> reprojection_distances_px(const BaProblem& problem, const BaLayout& layout,
                                              std::span<const BaPoint> points,
                                              std::span<const BaKeyframe> keyframes) {
  std::vector<double> d(problem.observations.size(), std::numeric_limits<double>::infinity());
  for (size_t j = 0; j < problem.observations.size(); ++j) {
    const BaObservation& o = problem.observations[j];
    const cv::Vec3d X_right = keyframes[layout.observation_keyframe[j]].right_from_model.apply(
        points[layout.observation_point[j]].X_model);
    cv::Point2d predicted;
    if (project(problem.rig, o.camera, X_right, &predicted)) d[j] = cv::norm(o.pixel - predicted);
  }
  return d;
}

double rms_px(std::span<const double> distances, std::span<const char> used) {
  double sum = 0;
  int n = 0;
  for (size_t j = 0; j < distances.size(); ++j) {
    if (!used[j]) continue;
    sum += distances[j] * distances[j];
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

void fill_report(const BaProblem& problem, const BaLayout& layout, BaResult* result) {
  const std::vector<double> initial =
      reprojection_distances_px(problem, layout, problem.points, problem.keyframes);
  result->initial_rms_px = rms_px(initial, layout.observation_used);
  result->residual_px =
      reprojection_distances_px(problem, layout, result->points, result->keyframes);
  result->final_rms_px = rms_px(result->residual_px, layout.observation_used);
  result->observation_used = layout.observation_used;
  result->num_observations_used = layout.num_used_observations;

  result->max_point_correction_mm = 0;
  result->max_point_correction_id = -1;
  for (size_t i = 0; i < problem.points.size(); ++i) {
    const double c = cv::norm(result->points[i].X_model - problem.points[i].X_model);
    if (c > result->max_point_correction_mm) {
      result->max_point_correction_mm = c;
      result->max_point_correction_id = problem.points[i].id;
    }
  }
  result->max_rotation_correction_deg = 0;
  result->max_translation_correction_mm = 0;
  for (size_t k = 0; k < problem.keyframes.size(); ++k) {
    const Pose& before = problem.keyframes[k].right_from_model;
    const Pose& after = result->keyframes[k].right_from_model;
    result->max_rotation_correction_deg =
        std::max(result->max_rotation_correction_deg, rotation_angle_deg(after.R, before.R));
    result->max_translation_correction_mm =
        std::max(result->max_translation_correction_mm, cv::norm(after.t - before.t));
  }
}

}  // namespace gazeflow
