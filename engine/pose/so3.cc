// Exponential map and left Jacobian of SO(3) (closed forms, Taylor series for small angles).
#include "engine/pose/so3.h"

#include <cmath>

namespace gazeflow {
namespace {
// Below this angle the closed-form coefficients lose precision to cancellation.
constexpr double kSmallAngle = 1e-4;
}  // namespace

cv::Matx33d hat(const cv::Vec3d& w) {
  return {0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0};
}

cv::Matx33d so3_exp(const cv::Vec3d& w) {
  const double th2 = w.dot(w);
  const double th = std::sqrt(th2);
  double a, b;  // exp = I + a W + b W^2
  if (th < kSmallAngle) {
    a = 1.0 - th2 / 6.0;
    b = 0.5 - th2 / 24.0;
  } else {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th2;
  }
  const cv::Matx33d W = hat(w);
  return cv::Matx33d::eye() + a * W + b * (W * W);
}

cv::Matx33d so3_left_jacobian(const cv::Vec3d& w) {
  const double th2 = w.dot(w);
  const double th = std::sqrt(th2);
  double b, c;  // J_l = I + b W + c W^2
  if (th < kSmallAngle) {
    b = 0.5 - th2 / 24.0;
    c = 1.0 / 6.0 - th2 / 120.0;
  } else {
    b = (1.0 - std::cos(th)) / th2;
    c = (th - std::sin(th)) / (th2 * th);
  }
  const cv::Matx33d W = hat(w);
  return cv::Matx33d::eye() + b * W + c * (W * W);
}

}  // namespace gazeflow
