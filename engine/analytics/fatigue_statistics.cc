// blink_parameters: means, the 90th percentile and shares over a set of blinks.
#include "engine/analytics/fatigue_statistics.h"

#include <algorithm>

#include "engine/analytics/frame_period.h"

namespace gazeflow {
namespace {

// Mean of f over the blinks where it is known; NaN if none.
template <typename F>
double mean_of(const std::vector<const ClosureEpisode*>& blinks, F f) {
  double sum = 0;
  int n = 0;
  for (const ClosureEpisode* b : blinks)
    if (const double v = f(*b); std::isfinite(v)) sum += v, ++n;
  return n > 0 ? sum / n : NAN;
}

}  // namespace

BlinkParameters blink_parameters(const std::vector<const ClosureEpisode*>& blinks,
                                 double minutes, double long_blink_s) {
  BlinkParameters p;
  p.count = static_cast<int>(blinks.size());
  if (minutes > 0) p.rate_per_min = p.count / minutes;
  if (blinks.empty()) return p;
  std::vector<double> d;
  int long_blinks = 0;
  for (const ClosureEpisode* b : blinks) {
    d.push_back(b->duration_s());
    long_blinks += reaches(b->duration_s(), long_blink_s);
  }
  std::sort(d.begin(), d.end());
  const double rank = 0.9 * (d.size() - 1);
  const size_t lo = static_cast<size_t>(rank);
  const size_t hi = std::min(lo + 1, d.size() - 1);
  p.duration_p90_s = d[lo] + (rank - lo) * (d[hi] - d[lo]);
  p.duration_mean_s = mean_of(blinks, [](const ClosureEpisode& b) { return b.duration_s(); });
  p.closing_mean_s = mean_of(blinks, [](const ClosureEpisode& b) { return b.closing_s; });
  p.reopening_mean_s = mean_of(blinks, [](const ClosureEpisode& b) { return b.reopening_s; });
  p.avr_mean_s = mean_of(blinks, [](const ClosureEpisode& b) { return b.avr_s(); });
  p.long_share = static_cast<double>(long_blinks) / p.count;
  return p;
}

}  // namespace gazeflow
