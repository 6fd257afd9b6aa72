// The live distraction monitor: per-frame zone samples in, completed events and threshold
// onsets out as they happen (no look-ahead), and session / per-task statistics.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/analytics_options.h"
#include "engine/analytics/blink_tracker.h"
#include "engine/analytics/driver_state.h"
#include "engine/analytics/event.h"
#include "engine/analytics/fatigue_monitor.h"
#include "engine/analytics/frame_period.h"
#include "engine/analytics/gaze_sample.h"
#include "engine/analytics/glance_tracker.h"
#include "engine/analytics/interval_event.h"
#include "engine/analytics/long_distraction.h"
#include "engine/analytics/off_road_window.h"
#include "engine/analytics/prc_window.h"
#include "engine/analytics/session_statistics.h"
#include "engine/analytics/task_timeline.h"

namespace gazeflow {

class DistractionMonitor {
 public:
  // Fails on options or tasks that do not Check().
  static Status Create(const AnalyticsOptions& options, std::vector<TaskInterval> tasks,
                       std::unique_ptr<DistractionMonitor>* out);

  // Feeds the next sample. Appends the events it completes to `completed` and the
  // thresholds it crosses to `onsets` (end_frame -1, value so far); either may be null.
  // Events completed at one sample come as blink, eyes_closed, off_road_glance,
  // long_distraction, visual_time_sharing, prc_low, prc_high, then the fatigue kinds
  // (microsleep, sleep, nod, unresponsive, perclos_high). Fails, changing nothing, on a
  // non-finite time, a time or frame not after the previous sample's, or after finish().
  Status add(const GazeSample& s, std::vector<Event>* completed, std::vector<Event>* onsets);
  // End of the session: closes the open glance, closure and events at their last frame.
  // Further calls do nothing.
  void finish(std::vector<Event>* completed);
  // The statistics so far; an open glance or closure counts up to the last sample.
  SessionStatistics statistics() const;
  // The driver's state after the last sample (docs/analytics.md "Driver state"); unknown
  // before the first.
  DriverState state() const { return state_; }

 private:
  DistractionMonitor(const AnalyticsOptions& options, std::vector<TaskInterval> tasks);
  void closed_glances(const std::vector<Glance>& closed, double period_s,
                      std::vector<Event>* completed, std::vector<Event>* onsets);
  void count(const std::vector<Event>& events, std::vector<Event>* out);

  AnalyticsOptions options_;
  std::vector<TaskInterval> tasks_;
  FramePeriod period_;
  GlanceTracker glances_;
  BlinkTracker blinks_;
  LongDistraction long_distraction_;
  OffRoadWindow off_road_window_;
  PrcWindow prc_window_;
  IntervalEvent time_sharing_, prc_low_, prc_high_;
  FatigueMonitor fatigue_;
  DriverState state_ = DriverState::kUnknown;

  FrameCounts session_;
  std::vector<FrameCounts> task_frames_;  // per task, interval tasks only
  std::vector<Glance> history_;           // closed glances, in order
  double prc_min_ = NAN, prc_max_ = NAN;  // over judged windows
  std::map<std::string, int> event_counts_;
  int off_road_onset_frame_ = -1;  // first frame of the glance whose onset was reported
  bool finished_ = false;
  bool has_prev_ = false;
  int prev_frame_ = 0;
  double prev_s_ = 0;
};

}  // namespace gazeflow
