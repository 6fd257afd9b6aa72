// The live fatigue monitor: PERCLOS, closure episodes (blinks, microsleeps, sleeps), nods and
// unresponsiveness from the per-frame closure and head/eye angles, their events and onsets,
// the driver state and the fatigue statistics (docs/analytics.md "Fatigue").
#pragma once
#include <cmath>
#include <deque>
#include <vector>

#include "engine/analytics/analytics_options.h"
#include "engine/analytics/closure_episodes.h"
#include "engine/analytics/driver_state.h"
#include "engine/analytics/event.h"
#include "engine/analytics/fatigue_statistics.h"
#include "engine/analytics/gaze_sample.h"
#include "engine/analytics/interval_event.h"
#include "engine/analytics/nod_detector.h"
#include "engine/analytics/perclos_window.h"
#include "engine/analytics/task_timeline.h"
#include "engine/analytics/unresponsive_detector.h"

namespace gazeflow {

class FatigueMonitor {
 public:
  // options must Check(); the DistractionMonitor checks them at Create.
  explicit FatigueMonitor(const AnalyticsOptions& options, std::vector<TaskInterval> tasks = {});

  // Feeds the next sample (times increasing, period_s from FramePeriod). Appends completed
  // events as microsleep, sleep, nod, unresponsive, perclos_high, and onsets; either may be
  // null.
  void add(const GazeSample& s, double period_s, std::vector<Event>* completed,
           std::vector<Event>* onsets);
  // End of the session: closes the open closure episode, unresponsive and perclos_high events
  // at their last frame. Further calls and samples do nothing.
  void finish(std::vector<Event>* completed);

  // Session statistics so far (the open closure episode counts in closed_max_s only).
  FatigueStatistics statistics() const;
  // The statistics of tasks[i]'s frames (start_s <= time < end_s): blinks and events that
  // start in them; no minutes or episodes. Empty for an instantaneous task.
  FatigueStatistics task_statistics(size_t i) const;

  // The state after the last sample (docs/analytics.md "Driver state"); `distracted`: the
  // distraction monitor's off-road glance or long distraction past its threshold.
  DriverState state(bool distracted) const;

 private:
  // Closure counts of the session, a task or a minute.
  struct Counts {
    int frames = 0, known = 0, p80 = 0, p70 = 0;
    double sum = 0;
    double first_s = NAN, last_s = NAN;
    double window_max = NAN;
    void add(double time_s, double closure, double window_p80);
  };
  void closure_events(const std::vector<ClosureEpisode>& ended, std::vector<Event>* done);
  void completed_events(const std::vector<Event>& events, std::vector<Event>* completed);
  FatigueStatistics summary(const Counts& c, bool whole_session) const;

  AnalyticsOptions o_;
  std::vector<TaskInterval> tasks_;
  ClosureEpisodes episodes_;
  NodDetector nods_;
  UnresponsiveDetector unresponsive_;
  PerclosWindow perclos_;
  IntervalEvent perclos_high_;

  Counts session_;
  std::vector<Counts> task_counts_;
  std::vector<Counts> minutes_;
  std::vector<ClosureEpisode> blinks_;     // completed blinks, shape included
  std::vector<FatigueEpisode> episodes_list_;
  std::deque<double> head_drops_;  // of the closure events not yet listed, in order
  double closed_max_s_ = 0;
  double drowsy_end_s_ = NAN;  // end of the latest microsleep, sleep or nod
  double p80_ = NAN;           // windowed P80 at the last sample
  bool face_ = false, finished_ = false, has_sample_ = false;
  double last_s_ = 0, period_s_ = 0;
};

}  // namespace gazeflow
