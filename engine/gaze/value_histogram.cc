// ValueHistogram: counts per bin and the quantile walk.
#include "engine/gaze/value_histogram.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

ValueHistogram::ValueHistogram(double lo, double hi, double resolution)
    : lo_(lo), resolution_(resolution),
      counts_(static_cast<size_t>(std::max(1.0, std::ceil((hi - lo) / resolution) + 1)), 0) {}

void ValueHistogram::add(double v) {
  if (!std::isfinite(v)) return;
  const long i = std::lround((v - lo_) / resolution_);
  ++counts_[std::clamp<long>(i, 0, static_cast<long>(counts_.size()) - 1)];
  ++total_;
}

double ValueHistogram::quantile(double q) const {
  if (total_ == 0) return NAN;
  const double want = q * (total_ - 1);
  int seen = 0;
  for (size_t i = 0; i < counts_.size(); ++i) {
    seen += counts_[i];
    if (seen > want) return lo_ + static_cast<double>(i) * resolution_;
  }
  return lo_ + static_cast<double>(counts_.size() - 1) * resolution_;
}

}  // namespace gazeflow
