// Runs the distraction monitor over a whole recorded sequence (the evaluator compares the
// truth's and the estimate's events and statistics this way).
#pragma once
#include <vector>

#include "base/status.h"
#include "engine/analytics/analytics_options.h"
#include "engine/analytics/event.h"
#include "engine/analytics/gaze_sample.h"
#include "engine/analytics/session_statistics.h"
#include "engine/analytics/task_timeline.h"

namespace gazeflow {

// Completed events in completion order (onsets dropped) and, when `stats` is given, the
// final statistics. Fails on bad options or tasks, or on a sample out of order.
Status analyse_offline(const std::vector<GazeSample>& samples, const AnalyticsOptions& options,
                       const std::vector<TaskInterval>& tasks, std::vector<Event>* events,
                       SessionStatistics* stats);

}  // namespace gazeflow
