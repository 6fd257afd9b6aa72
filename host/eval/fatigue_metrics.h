// Fatigue scores (docs/evaluation.md "Fatigue"): lid-closure error, PERCLOS per window and for
// the session, fatigue events matched by kind (onset and duration), false alarms per hour.
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"
#include "host/eval/eval_report.h"

namespace gazeflow {

// The event kinds FatigueEval scores (engine/analytics event_kind), in report order, and the
// ones whose unmatched estimates count as false alarms (all but perclos_high).
inline constexpr const char* kFatigueEventKinds[] = {"microsleep", "sleep", "nod", "unresponsive",
                                                     "perclos_high"};
inline constexpr const char* kFatigueAlarmKinds[] = {"microsleep", "sleep", "nod", "unresponsive"};
bool is_fatigue_kind(const std::string& kind);

// Closure per frame of one side: right eye, left eye and the combined value (NaN = unknown).
struct ClosureSeries {
  std::vector<double> right, left, mean;
};

// Mean |estimate - truth| over the frames where both are known, per eye and combined; frames
// counts the frames with an estimated combined closure, coverage = frames / size.
ClosureEval closure_error(const ClosureSeries& truth, const ClosureSeries& estimate);

// P80 of the truth and of the estimate, each from PerclosWindow(window_s, 0.5) fed every frame
// (times increasing, the period from FramePeriod), read at the last frame of each consecutive
// window [t0 + k window_s, t0 + (k + 1) window_s) that the frames fill (t0 = times[0]); the
// session values are left NaN (fatigue_scores fills them).
PerclosEval perclos_windows(const std::vector<double>& times, const std::vector<double>& truth,
                            const std::vector<double>& estimate, double window_s);

// Events of `kind` matched one to one: true events in onset order each take the unmatched
// estimated event of that kind whose onset is within onset_tolerance_s of theirs and whose
// duration is within duration_tolerance x the true duration of theirs, the nearest onset first.
// `estimate_matched`, when given, gets one flag per event of `estimate` (of any kind) and has
// the matched ones of this kind set.
FatigueEventMatch match_fatigue_events(const std::string& kind, const std::vector<Event>& truth,
                                       const std::vector<Event>& estimate,
                                       double onset_tolerance_s, double duration_tolerance,
                                       std::vector<bool>* estimate_matched = nullptr);

// truth[i] and estimate[i] are the same timeline frame (the frames after init), their closure
// the combined closure of truth_closure / est_closure. Runs the analytics on both (default
// AnalyticsOptions but perclos_window_s = options.perclos_window_s). Fails only when the
// analytics reject the samples. `available` is left false.
Status fatigue_scores(const std::vector<GazeSample>& truth, const std::vector<GazeSample>& estimate,
                      const ClosureSeries& truth_closure, const ClosureSeries& est_closure,
                      const EvalOptions& options, FatigueEval* out);

}  // namespace gazeflow
