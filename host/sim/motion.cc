// Minimum-jerk tracks, sway and blink profiles.
#include "host/sim/motion.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

double min_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

void Track::move(double t0, double duration, double value) {
  const double start = std::max(t0, end_time());
  segs_.push_back({start, start + std::max(duration, 1e-6), end_value(), value});
}

void Track::move_at_speed(double t0, double peak_speed, double value) {
  move(t0, 1.875 * std::abs(value - end_value()) / peak_speed, value);
}

double Track::at(double t) const {
  if (segs_.empty() || t < segs_.front().t0) return initial_;
  // Last segment starting at or before t.
  auto it = std::upper_bound(segs_.begin(), segs_.end(), t,
                             [](double x, const Seg& s) { return x < s.t0; });
  const Seg& s = *(it - 1);
  if (t >= s.t1) return s.v1;
  return s.v0 + (s.v1 - s.v0) * min_jerk((t - s.t0) / (s.t1 - s.t0));
}

double Wobble::at(double t) const {
  double v = 0;
  for (const auto& w : terms_) v += w.a * std::sin(2 * M_PI * w.f * t + w.p);
  return v;
}

double blink_closure(const std::vector<Blink>& blinks, double t) {
  double c = 0;
  for (const auto& b : blinks) {
    if (t < b.t0 || t > b.t0 + b.duration) continue;
    const double u = (t - b.t0) / b.duration;
    const double v = u < 0.35 ? min_jerk(u / 0.35) : 1 - min_jerk((u - 0.35) / 0.65);
    c = std::max(c, v * b.depth);
  }
  return c;
}

double long_closure(const std::vector<Closure>& closures, double t) {
  double c = 0;
  for (const auto& k : closures) {
    if (t < k.t0 || t > k.end()) continue;
    const double u = t - k.t0;
    double v;
    if (u < k.closing) v = min_jerk(u / k.closing);
    else if (u < k.closing + k.hold) v = 1;
    else v = 1 - min_jerk((u - k.closing - k.hold) / k.opening);
    c = std::max(c, v);
  }
  return c;
}

double nod_pitch(const std::vector<Closure>& closures, double t) {
  double p = 0;
  for (const auto& k : closures) {
    if (k.nod_deg == 0 || t < k.t0 || t > k.end()) continue;
    const double u = t - k.t0, sink = k.closing + k.hold, back = 0.6 * k.opening;
    if (u < sink) p += k.nod_deg * min_jerk(u / sink);
    else if (u < sink + back) p += k.nod_deg * (1 - min_jerk((u - sink) / back));
  }
  return p;
}

}  // namespace gazeflow
