// Table 7.1 binning and relative ground-truth rotation.
#include "host/eval/rotation_metrics.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {
namespace {

BinError bin(const char* name, double lo, double hi, bool hi_inclusive, double thesis) {
  BinError b;
  b.bin = name;
  b.lo_deg = lo;
  b.hi_deg = hi;
  b.hi_inclusive = hi_inclusive;
  b.thesis = thesis;
  return b;
}

}  // namespace

cv::Matx33d truth_rotation(const TruthRow& r) {
  return rotation_from_ypr({r.yaw_deg, r.pitch_deg, r.roll_deg});
}

cv::Matx33d relative_rotation(const cv::Matx33d& R_t, const cv::Matx33d& R_init) {
  return R_t * R_init.t();
}

// Thesis Table 7.1, rows "with BA".
std::vector<BinError> thesis_yaw_bins() {
  return {bin("[0,15)", 0, 15, false, 0.98), bin("[15,30)", 15, 30, false, 1.54),
          bin("[30,45)", 30, 45, false, 3.04), bin("[45,90]", 45, 90, true, 8.54)};
}

std::vector<BinError> thesis_pitch_bins() {
  return {bin("[0,15)", 0, 15, false, 1.81), bin("[15,30)", 15, 30, false, 4.70),
          bin("[30,45)", 30, 45, false, 6.34)};
}

std::vector<BinError> thesis_roll_bins() {
  return {bin("[0,15)", 0, 15, false, 1.16), bin("[15,30)", 15, 30, false, 1.75)};
}

BinAccumulator::BinAccumulator(std::vector<BinError> bins)
    : bins_(std::move(bins)), sums_(bins_.size(), 0.0) {}

void BinAccumulator::add(double true_deg, double est_deg) {
  const double a = std::fabs(true_deg);
  for (size_t i = 0; i < bins_.size(); ++i) {
    const auto& b = bins_[i];
    const bool inside = a >= b.lo_deg && (b.hi_inclusive ? a <= b.hi_deg : a < b.hi_deg);
    if (!inside) continue;
    sums_[i] += std::fabs(angle_diff_deg(est_deg, true_deg));
    ++bins_[i].frames;
    return;
  }
}

std::vector<BinError> BinAccumulator::result() const {
  auto out = bins_;
  for (size_t i = 0; i < out.size(); ++i)
    if (out[i].frames > 0) out[i].mean_abs_err = sums_[i] / out[i].frames;
  return out;
}

FrontalReturnEval frontal_return(const std::vector<double>& true_angle,
                                 const std::vector<double>& err, const EvalOptions& options) {
  FrontalReturnEval out;
  if (true_angle.empty()) return out;
  out.excursion_deg = *std::max_element(true_angle.begin(), true_angle.end());
  if (!(out.excursion_deg >= options.min_excursion_deg)) return out;
  // After the last frame at least min_excursion_deg out: the way back and what follows.
  size_t last_out = 0;
  for (size_t i = 0; i < true_angle.size(); ++i)
    if (true_angle[i] >= options.min_excursion_deg) last_out = i;
  double sum = 0;
  for (size_t i = last_out; i < true_angle.size(); ++i) {
    if (true_angle[i] >= options.frontal_deg || std::isnan(err[i])) continue;
    sum += err[i];
    ++out.frames;
  }
  if (out.frames) out.mean_err_deg = sum / out.frames;
  return out;
}

}  // namespace gazeflow
