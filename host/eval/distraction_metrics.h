// Distraction scores: the analytics of engine/analytics run on the truth and on the
// estimate, compared by PRC, eyes-off-road time, blinks and events matched in time.
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"
#include "host/eval/eval_report.h"

namespace gazeflow {

// Events of `kind` only. A true event is found when an estimated one overlaps it after both
// are widened by tolerance_s on each side; an estimated event overlapping no true one after
// that widening is invented.
EventMatch match_events(const std::string& kind, const std::vector<Event>& truth,
                        const std::vector<Event>& estimate, double tolerance_s);

// truth[i] and estimate[i] are the same timeline frame. The analytics use the default
// AnalyticsOptions with options.blink_eye_open_below as the closed threshold. Fails only when
// the analytics reject the samples (times not increasing). `available` is left false.
Status distraction_scores(const std::vector<GazeSample>& truth,
                          const std::vector<GazeSample>& estimate, const EvalOptions& options,
                          DistractionEval* out);

}  // namespace gazeflow
