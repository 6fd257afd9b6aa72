// Histograms of the apertures seen, overall and per eye-pitch bin, and the closure between
// their shut and open quantiles (lid_closure.h).
#include "engine/gaze/lid_closure.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

Status LidClosureOptions::Check() const {
  if (!(open_quantile > 0 && open_quantile < 1) || !(shut_quantile >= 0 && shut_quantile < open_quantile))
    return Status::Error("lid closure: need 0 <= shut_quantile < open_quantile < 1");
  if (!(max_shut_share >= 0 && max_shut_share < 1))
    return Status::Error("lid closure: max_shut_share must be in [0, 1)");
  if (min_samples < 1 || min_bin_samples < 1)
    return Status::Error("lid closure: min_samples and min_bin_samples must be >= 1");
  if (!(bin_deg > 0) || !(max_pitch_deg > 0) || !(max_aperture > 0) || !(resolution > 0) ||
      max_aperture / resolution > 1e5 || max_pitch_deg / bin_deg > 1e3 || !(extrapolate_bins >= 0))
    return Status::Error("lid closure: bin_deg, max_pitch_deg, max_aperture and resolution must be > 0");
  return Status::Ok();
}

LidClosure::LidClosure(const LidClosureOptions& o)
    : options_(o),
      all_(0, o.max_aperture, o.resolution),
      by_pitch_(2 * static_cast<size_t>(std::ceil(o.max_pitch_deg / o.bin_deg)),
                ValueHistogram(0, o.max_aperture, o.resolution)) {}

int LidClosure::bin(double pitch) const {
  if (!std::isfinite(pitch) || std::abs(pitch) >= options_.max_pitch_deg) return -1;
  return std::clamp(static_cast<int>(std::floor((pitch + options_.max_pitch_deg) / options_.bin_deg)),
                    0, static_cast<int>(by_pitch_.size()) - 1);
}

void LidClosure::add(double aperture, double pitch) {
  if (!std::isfinite(aperture)) return;
  all_.add(aperture);
  if (const int b = bin(pitch); b >= 0) by_pitch_[b].add(aperture);
}

double LidClosure::open_aperture(double pitch) const {
  if (all_.total() < options_.min_samples) return NAN;
  const double overall = all_.quantile(options_.open_quantile);
  if (!std::isfinite(pitch)) return overall;
  // The open aperture against the eye's pitch, a line weighted by the bins' samples through
  // the open quantiles of the bins seen often enough; used up to extrapolate_bins beyond the
  // outermost such bins, the overall quantile where fewer than two are far enough apart.
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, lo = INFINITY, hi = -INFINITY;
  for (size_t b = 0; b < by_pitch_.size(); ++b) {
    const ValueHistogram& h = by_pitch_[b];
    if (h.total() < options_.min_bin_samples) continue;
    const double x = (static_cast<double>(b) + 0.5) * options_.bin_deg - options_.max_pitch_deg;
    const double y = h.quantile(options_.open_quantile);
    const double w = h.total();
    sw += w, sx += w * x, sy += w * y, sxx += w * x * x, sxy += w * x * y;
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  if (!(hi - lo >= 2 * options_.bin_deg)) return overall;
  const double var = sxx / sw - (sx / sw) * (sx / sw);
  const double slope = (sxy / sw - (sx / sw) * (sy / sw)) / var;
  const double reach = options_.extrapolate_bins * options_.bin_deg;
  const double x = std::clamp(pitch, lo - reach, hi + reach);
  return sy / sw + slope * (x - sx / sw);
}

double LidClosure::shut_aperture() const {
  if (all_.total() < options_.min_samples) return NAN;
  const double shut = all_.quantile(options_.shut_quantile);
  const double open = all_.quantile(options_.open_quantile);
  return shut <= options_.max_shut_share * open ? shut : 0.0;
}

double LidClosure::closure(double aperture, double pitch) const {
  const double open = open_aperture(pitch), shut = shut_aperture();
  if (!std::isfinite(aperture) || !(open > shut)) return NAN;
  return std::clamp((open - aperture) / (open - shut), 0.0, 1.0);
}

}  // namespace gazeflow
