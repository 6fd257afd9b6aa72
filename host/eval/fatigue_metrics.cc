// Fatigue scores: closure error, PERCLOS windows, event matching and false alarms.
#include "host/eval/fatigue_metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/analytics/analyse_offline.h"
#include "engine/analytics/frame_period.h"
#include "engine/analytics/perclos_window.h"

namespace gazeflow {
namespace {

// Mean |e - t| over the frames where both are known; *frames gets their count.
double mean_abs_err(const std::vector<double>& t, const std::vector<double>& e, int* frames) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < t.size() && i < e.size(); ++i)
    if (std::isfinite(t[i]) && std::isfinite(e[i])) sum += std::abs(e[i] - t[i]), ++n;
  *frames = n;
  return n ? sum / n : std::nan("");
}

}  // namespace

bool is_fatigue_kind(const std::string& kind) {
  return std::any_of(std::begin(kFatigueEventKinds), std::end(kFatigueEventKinds),
                     [&](const char* k) { return kind == k; });
}

ClosureEval closure_error(const ClosureSeries& truth, const ClosureSeries& estimate) {
  ClosureEval c;
  c.frames_after_init = static_cast<int>(truth.mean.size());
  int both = 0;
  c.mean_abs_err = mean_abs_err(truth.mean, estimate.mean, &both);
  c.frames = static_cast<int>(std::count_if(estimate.mean.begin(), estimate.mean.end(),
                                            [](double v) { return std::isfinite(v); }));
  if (c.frames_after_init > 0) c.coverage = static_cast<double>(c.frames) / c.frames_after_init;
  c.mean_abs_err_right = mean_abs_err(truth.right, estimate.right, &c.frames_right);
  c.mean_abs_err_left = mean_abs_err(truth.left, estimate.left, &c.frames_left);
  return c;
}

PerclosEval perclos_windows(const std::vector<double>& times, const std::vector<double>& truth,
                            const std::vector<double>& estimate, double window_s) {
  PerclosEval p;
  p.window_s = window_s;
  if (times.empty()) return p;
  constexpr double kMinCoverage = 0.5;
  PerclosWindow tw(window_s, kMinCoverage), ew(window_s, kMinCoverage);
  FramePeriod period;
  double boundary = times[0] + window_s;
  for (size_t i = 0; i < times.size(); ++i) {
    period.add(times[i]);
    const double dt = period.period_s();
    const PerclosWindow::Value t = tw.add(times[i], dt, truth[i]);
    const PerclosWindow::Value e = ew.add(times[i], dt, estimate[i]);
    // The last frame of the window: its own end reaches the boundary.
    if (!reaches(times[i] + dt, boundary)) continue;
    PerclosWindowScore w;
    w.start_s = boundary - window_s;
    w.end_s = boundary;
    w.truth = t.p80;
    w.estimate = e.p80;
    if (std::isfinite(w.truth) && std::isfinite(w.estimate))
      w.abs_err_points = 100 * std::abs(w.estimate - w.truth);
    p.windows.push_back(w);
    // A gap of more than a window skips the windows it covers.
    while (reaches(times[i] + dt, boundary)) boundary += window_s;
  }
  double sum = 0;
  for (const PerclosWindowScore& w : p.windows) {
    if (!std::isfinite(w.abs_err_points)) continue;
    ++p.scored;
    sum += w.abs_err_points;
    p.max_abs_err_points = std::isnan(p.max_abs_err_points)
                               ? w.abs_err_points
                               : std::max(p.max_abs_err_points, w.abs_err_points);
  }
  if (p.scored) p.mean_abs_err_points = sum / p.scored;
  return p;
}

FatigueEventMatch match_fatigue_events(const std::string& kind, const std::vector<Event>& truth,
                                       const std::vector<Event>& estimate,
                                       double onset_tolerance_s, double duration_tolerance,
                                       std::vector<bool>* estimate_matched) {
  FatigueEventMatch m;
  m.kind = kind;
  std::vector<const Event*> t;
  for (const Event& e : truth)
    if (e.kind == kind) t.push_back(&e);
  std::stable_sort(t.begin(), t.end(),
                   [](const Event* a, const Event* b) { return a->start_s < b->start_s; });
  std::vector<bool> own(estimate.size(), false);
  std::vector<bool>& used = estimate_matched ? *estimate_matched : own;
  if (used.size() != estimate.size()) used.assign(estimate.size(), false);
  for (const Event& e : estimate) m.estimated += e.kind == kind;
  m.truth = static_cast<int>(t.size());
  constexpr double kSlack = 1e-6;  // frame times like i / 30.0 hit the tolerances exactly
  for (const Event* te : t) {
    int best = -1;
    double best_dt = 0;
    for (size_t j = 0; j < estimate.size(); ++j) {
      const Event& ee = estimate[j];
      if (used[j] || ee.kind != kind) continue;
      const double dt = std::abs(ee.start_s - te->start_s);
      const double dd = std::abs(ee.duration_s() - te->duration_s());
      if (dt > onset_tolerance_s + kSlack || dd > duration_tolerance * te->duration_s() + kSlack)
        continue;
      if (best < 0 || dt < best_dt) best = static_cast<int>(j), best_dt = dt;
    }
    if (best >= 0) used[best] = true, ++m.found;
  }
  if (m.truth) m.recall = static_cast<double>(m.found) / m.truth;
  if (m.estimated) m.precision = static_cast<double>(m.found) / m.estimated;
  return m;
}

Status fatigue_scores(const std::vector<GazeSample>& truth, const std::vector<GazeSample>& estimate,
                      const ClosureSeries& truth_closure, const ClosureSeries& est_closure,
                      const EvalOptions& options, FatigueEval* out) {
  AnalyticsOptions analytics;
  analytics.perclos_window_s = options.perclos_window_s;
  std::vector<Event> truth_events, est_events;
  SessionStatistics ts, es;
  if (Status s = analyse_offline(truth, analytics, {}, &truth_events, &ts); !s.ok()) return s;
  if (Status s = analyse_offline(estimate, analytics, {}, &est_events, &es); !s.ok()) return s;
  FatigueEval f;
  f.closure = closure_error(truth_closure, est_closure);
  std::vector<double> times;
  times.reserve(truth.size());
  for (const GazeSample& s : truth) times.push_back(s.time_s);
  f.perclos = perclos_windows(times, truth_closure.mean, est_closure.mean, options.perclos_window_s);
  f.perclos.session_truth = ts.fatigue.perclos;
  f.perclos.session_estimate = es.fatigue.perclos;
  f.perclos.session_diff_points = 100 * (es.fatigue.perclos - ts.fatigue.perclos);
  std::vector<bool> matched(est_events.size(), false);
  for (const char* kind : kFatigueEventKinds)
    f.events.push_back(match_fatigue_events(kind, truth_events, est_events,
                                            options.fatigue_onset_tolerance_s,
                                            options.fatigue_duration_tolerance, &matched));
  for (size_t j = 0; j < est_events.size(); ++j)
    f.false_alarms += !matched[j] && std::any_of(std::begin(kFatigueAlarmKinds),
                                                 std::end(kFatigueAlarmKinds),
                                                 [&](const char* k) { return est_events[j].kind == k; });
  if (!times.empty()) {
    FramePeriod period;
    for (double t : times) period.add(t);
    f.hours = (times.back() - times.front() + period.period_s()) / 3600.0;
  }
  if (f.hours > 0) f.false_alarms_per_hour = f.false_alarms / f.hours;
  *out = std::move(f);
  return Status::Ok();
}

}  // namespace gazeflow
