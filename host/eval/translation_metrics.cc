// Least-squares head-frame offset and translation residuals.
#include "host/eval/translation_metrics.h"

#include <cmath>

namespace gazeflow {

TranslationEval translation_errors(const std::vector<TranslationSample>& samples) {
  TranslationEval out;
  if (samples.empty()) return out;
  // min_o sum |t_est - t_gt - R o|^2 has normal equations (sum R^T R) o = sum R^T (t_est - t_gt);
  // R^T R = I for a rotation, so o is the mean of the head-frame differences.
  cv::Vec3d o(0, 0, 0);
  for (const auto& s : samples) o += s.R_gt.t() * (s.t_est - s.t_gt);
  o *= 1.0 / static_cast<double>(samples.size());
  std::vector<double> residuals;
  residuals.reserve(samples.size());
  for (const auto& s : samples) residuals.push_back(cv::norm(s.t_est - s.t_gt - s.R_gt * o));
  out.head_offset_mm = o;
  out.residual_mm = summarize_errors(std::move(residuals));
  return out;
}

}  // namespace gazeflow
