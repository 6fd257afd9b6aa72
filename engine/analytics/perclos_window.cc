// PerclosWindow: counts of known, >= 0.8 and >= 0.7 closed frames and the closure sum in the
// trailing window.
#include "engine/analytics/perclos_window.h"

#include <algorithm>

#include "engine/analytics/frame_period.h"

namespace gazeflow {
namespace {

// The lid-closure levels of PERCLOS: P80 (Wierwille et al. 1994, the measure validated by
// Dinges & Grace 1998) and the laxer P70.
constexpr double kP80 = 0.8, kP70 = 0.7;

}  // namespace

PerclosWindow::PerclosWindow(double window_s, double min_coverage)
    : window_s_(window_s), min_coverage_(min_coverage) {}

PerclosWindow::Value PerclosWindow::add(double time_s, double period_s, double closure) {
  if (!has_first_) has_first_ = true, first_s_ = time_s;
  const bool known = !std::isnan(closure);
  Frame f{time_s, known, known && closure >= kP80, known && closure >= kP70,
          known ? closure : 0.0};
  frames_.push_back(f);
  known_ += f.known, p80_ += f.p80, p70_ += f.p70, sum_ += f.closure;
  // Half a period of slack, as in PrcWindow: frame times jitter, window edges fall between
  // frames.
  const double slack = std::max(kTimeEpsilon, 0.5 * period_s);
  const double from = time_s + period_s - window_s_;
  while (frames_.front().time_s < from - slack) {
    const Frame& old = frames_.front();
    known_ -= old.known, p80_ -= old.p80, p70_ -= old.p70, sum_ -= old.closure;
    frames_.pop_front();
  }
  if (known_ == 0) sum_ = 0;  // no drift from repeated subtraction
  Value v;
  const bool full = time_s + period_s - first_s_ >= window_s_ - slack;
  if (!full || known_ == 0 ||
      known_ < min_coverage_ * static_cast<double>(frames_.size()) - 1e-9)
    return v;
  v.p80 = static_cast<double>(p80_) / known_;
  v.p70 = static_cast<double>(p70_) / known_;
  v.em = std::clamp(sum_ / known_, 0.0, 1.0);
  return v;
}

}  // namespace gazeflow
