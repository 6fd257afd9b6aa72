// Loss/recovery runs and blink event matching.
#include "host/eval/event_metrics.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {
namespace {

bool overlaps(const FrameRun& a, const FrameRun& b, int tolerance) {
  return a.first <= b.last + tolerance && b.first <= a.last + tolerance;
}

}  // namespace

std::vector<FrameRun> runs_of(const std::vector<bool>& flags) {
  std::vector<FrameRun> runs;
  for (int i = 0; i < static_cast<int>(flags.size()); ++i) {
    if (!flags[i]) continue;
    if (!runs.empty() && runs.back().last == i - 1)
      runs.back().last = i;
    else
      runs.push_back({i, i});
  }
  return runs;
}

LossEval loss_and_recovery(const std::vector<double>& time_s, const std::vector<bool>& lost) {
  LossEval e;
  e.frames = static_cast<int>(lost.size());
  e.lost_frames = static_cast<int>(std::count(lost.begin(), lost.end(), true));
  if (e.frames > 0) e.lost_fraction = static_cast<double>(e.lost_frames) / e.frames;
  const auto runs = runs_of(lost);
  e.events = static_cast<int>(runs.size());
  double sum = 0, worst = 0;
  for (const auto& r : runs) {
    if (r.last + 1 >= e.frames) continue;  // still lost when the session ends
    const double dt = time_s[r.last + 1] - time_s[r.first];
    sum += dt;
    worst = std::max(worst, dt);
    ++e.recovered;
  }
  if (e.recovered > 0) {
    e.recover_mean_s = sum / e.recovered;
    e.recover_max_s = worst;
  }
  return e;
}

BlinkEval blink_scores(const std::vector<double>& truth_open, const std::vector<double>& est_open,
                       const EvalOptions& options) {
  const double thr = options.blink_eye_open_below;
  std::vector<bool> t(truth_open.size()), s(est_open.size());
  for (size_t i = 0; i < t.size(); ++i) t[i] = truth_open[i] < thr;
  for (size_t i = 0; i < s.size(); ++i) s[i] = !std::isnan(est_open[i]) && est_open[i] < thr;
  const auto truth_runs = runs_of(t), est_runs = runs_of(s);
  BlinkEval b;
  b.truth_blinks = static_cast<int>(truth_runs.size());
  b.estimated_blinks = static_cast<int>(est_runs.size());
  const int tol = options.blink_match_tolerance_frames;
  for (const auto& tr : truth_runs)
    if (std::any_of(est_runs.begin(), est_runs.end(),
                    [&](const FrameRun& er) { return overlaps(tr, er, tol); }))
      ++b.truth_detected;
  for (const auto& er : est_runs)
    if (std::any_of(truth_runs.begin(), truth_runs.end(),
                    [&](const FrameRun& tr) { return overlaps(tr, er, tol); }))
      ++b.estimated_matched;
  if (b.estimated_blinks > 0)
    b.precision = static_cast<double>(b.estimated_matched) / b.estimated_blinks;
  if (b.truth_blinks > 0) b.recall = static_cast<double>(b.truth_detected) / b.truth_blinks;
  return b;
}

}  // namespace gazeflow
