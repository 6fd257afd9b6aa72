// The distraction analytics of one running session (docs/analytics.md): each FrameResult
// becomes a GazeSample for a DistractionMonitor, completed events go to events.csv at once.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/distraction_monitor.h"
#include "engine/pipeline/frame_result.h"
#include "host/io/events_csv.h"
#include "host/run/summary.h"

namespace gazeflow {

// valid = a pose and a gaze; zone = the gaze zone; eye_open = mean of the known eyes (NaN
// when neither is known, which the monitor counts as open); face, closure and the head
// angles from the pose; the eye angles only from a frame whose eyes were measured.
GazeSample gaze_sample(const FrameResult& r);

class SessionAnalytics {
 public:
  // Checks the options and tasks and creates `events_path` with its header.
  Status open(const std::string& events_path, const AnalyticsOptions& options,
              std::vector<TaskInterval> tasks);
  // Feeds r (frames in order) and appends the events it completes; errors name events.csv.
  Status add(const FrameResult& r);
  // End of the session: closes what is still open and writes those events. Once only.
  Status finish();
  // Closes events.csv (after finish()).
  Status close() { return events_.close(); }

  // Called with each event once it is in events.csv (gazeflow live publishes them).
  void set_event_listener(std::function<void(const Event&)> f) { on_event_ = std::move(f); }
  // Called with each onset as its threshold is crossed (end_frame -1, the value so far; an
  // unresponsive driver's escalations too). Onsets are not written to events.csv.
  void set_onset_listener(std::function<void(const Event&)> f) { on_onset_ = std::move(f); }

  SessionStatistics statistics() const { return monitor_->statistics(); }
  // The driver state after the last add() (docs/analytics.md "Driver state").
  DriverState state() const { return monitor_->state(); }
  const GazeSummary& gaze() const { return gaze_; }
  const std::string& events_path() const { return events_.path(); }
  int events_written() const { return events_written_; }

 private:
  Status write(const std::vector<Event>& events);

  std::unique_ptr<DistractionMonitor> monitor_;
  EventsWriter events_;
  GazeSummary gaze_;
  int events_written_ = 0;
  bool finished_ = false;
  std::function<void(const Event&)> on_event_, on_onset_;
};

}  // namespace gazeflow
