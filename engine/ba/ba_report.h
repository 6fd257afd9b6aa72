// What a BaResult reports about a solution, computed the same way for every backend:
// reprojection distances in the distorted images (eq. 5.21), their RMS, and the corrections.
#pragma once
#include <span>
#include <vector>

#include "engine/ba/ba_problem_layout.h"
#include "engine/ba/bundle_adjuster.h"

namespace gazeflow {

// |x_measured - x_predicted| per observation, px, through the full distorted projection of the
// observation's camera (engine/geometry/projection.h); +inf where the point is behind it.
std::vector<double> reprojection_distances_px(const BaProblem& problem, const BaLayout& layout,
                                              std::span<const BaPoint> points,
                                              std::span<const BaKeyframe> keyframes);

// RMS of `distances` over the used observations (0 when none is used).
double rms_px(std::span<const double> distances, std::span<const char> used);

// Fills result->residual_px, final_rms_px and the max_* corrections from result->points /
// keyframes against the problem's values, and initial_rms_px from the problem itself.
void fill_report(const BaProblem& problem, const BaLayout& layout, BaResult* result);

}  // namespace gazeflow
