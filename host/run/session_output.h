// One session's output directory: poses.csv written row by row as results arrive (flushed, so
// an interrupted run keeps its rows), with the gaze stage events.csv from the distraction
// analytics, and the counters summary.json reports.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/analytics/analytics_options.h"
#include "engine/analytics/task_timeline.h"
#include "engine/pipeline/frame_result.h"
#include "host/io/poses_csv.h"
#include "host/run/session_analytics.h"
#include "base/status.h"

namespace gazeflow {

// The distraction analytics a session output runs (gazeflow run --gaze on).
struct AnalyticsSetup {
  AnalyticsOptions options;
  std::vector<TaskInterval> tasks;  // --tasks
};

class SessionOutput {
 public:
  // Creates `dir` (mkdir -p) and dir/poses.csv with its header, and with `analytics`
  // dir/events.csv with its header; errors name the path.
  Status open(const std::string& dir, const std::optional<AnalyticsSetup>& analytics = {});
  // Appends r's row (and the events it completes). Rows must come in frame order (the
  // graph's sink guarantees it).
  Status write(const FrameResult& r);
  // End of the session: the analytics' open glances and events are closed and written.
  Status finish();

  const std::string& dir() const { return dir_; }
  std::string poses_path() const { return dir_ + "/poses.csv"; }
  std::string summary_path() const { return dir_ + "/summary.json"; }
  std::string events_path() const { return dir_ + "/events.csv"; }
  // Null when the output runs no analytics.
  const SessionAnalytics* analytics() const { return analytics_.get(); }

  int frames() const { return frames_; }
  int frames_with_pose() const { return with_pose_; }
  // First row with model_created (-1 before).
  int init_frame() const { return init_frame_; }
  // Rows with a pose over rows from the first model creation on; NaN before it.
  double success_rate_after_init() const;
  TrackerState last_state() const { return last_state_; }

 private:
  std::string dir_;
  PosesWriter writer_;
  std::unique_ptr<SessionAnalytics> analytics_;
  int frames_ = 0, with_pose_ = 0;
  int init_frame_ = -1, after_init_ = 0, with_pose_after_init_ = 0;
  TrackerState last_state_ = TrackerState::kInitialising;
};

}  // namespace gazeflow
