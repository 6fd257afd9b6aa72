// SO(3) helpers for the LM pose parametrisation (§5.3.2): exponential map of an axis-angle
// vector and its left Jacobian, so the reprojection derivative can be written analytically.
#pragma once
#include <opencv2/core.hpp>

namespace gazeflow {

// [w]x, the cross-product matrix: hat(w) * v = w x v.
cv::Matx33d hat(const cv::Vec3d& w);
// Rodrigues' formula exp([w]x), series-expanded near 0.
cv::Matx33d so3_exp(const cv::Vec3d& w);
// Left Jacobian J_l(w): d/dw (exp([w]x) * p) = -[exp([w]x) p]x * J_l(w).
cv::Matx33d so3_left_jacobian(const cv::Vec3d& w);

}  // namespace gazeflow
