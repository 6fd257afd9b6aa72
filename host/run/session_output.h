// One session's output directory, written as a transaction (docs/guarantees.md): a run marker
// while the run lasts, the outputs of an earlier run removed at its start, poses.csv and
// events.csv row by row (whole rows, so an interrupted run keeps what it wrote), and
// summary.json written last and atomically.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/analytics/analytics_options.h"
#include "engine/analytics/task_timeline.h"
#include "engine/pipeline/frame_result.h"
#include "host/io/output_files.h"
#include "host/io/openface_csv.h"
#include "host/io/poses_csv.h"
#include "host/run/session_analytics.h"
#include "host/run/summary.h"
#include "base/status.h"

namespace gazeflow {

// The distraction analytics a session output runs (gazeflow run --gaze on).
struct AnalyticsSetup {
  AnalyticsOptions options;
  std::vector<TaskInterval> tasks;  // --tasks
};

// An error when `dir` holds files of an output's names (poses.csv, events.csv, summary.json,
// eval.json, openface.csv, live.json) that no gazeflow run wrote: a run never overwrites those
// (docs/guarantees.md). An absent directory, or one without such files, is fine.
Status check_output_dir_writable(const std::string& dir);

class SessionOutput {
 public:
  SessionOutput() = default;
  ~SessionOutput();
  SessionOutput(const SessionOutput&) = delete;
  SessionOutput& operator=(const SessionOutput&) = delete;

  // Creates `dir` (mkdir -p) and takes its run marker (an error while another live run holds
  // it), removes an earlier run's summary.json, eval.json and events.csv, and creates
  // poses.csv (and with `analytics` events.csv) with the header. `fps` times the rows of
  // missing frames. Errors name the path.
  // With `openface`, openface.csv gets every row too (--export openface).
  Status open(const std::string& dir, const std::optional<AnalyticsSetup>& analytics = {},
              double fps = 30, bool openface = false);
  // Appends r's row (and the events it completes). Rows must come in frame order (the
  // graph's sink guarantees it); frame numbers skipped since the last row (a session read
  // with --allow-gaps) get rows with success = 0 first.
  Status write(const FrameResult& r);
  // End of the session: the analytics' open glances and events are closed and written.
  Status finish();
  // Closes the row files, writes summary.json atomically and drops the run marker: from
  // here on the directory is a complete output. The first error of the row files wins.
  Status commit(const RunSummary& summary);
  bool committed() const { return committed_; }  // summary.json was written

  const std::string& dir() const { return dir_; }
  std::string poses_path() const { return dir_ + "/" + output_files::kPoses; }
  std::string summary_path() const { return dir_ + "/" + output_files::kSummary; }
  std::string events_path() const { return dir_ + "/" + output_files::kEvents; }
  std::string openface_path() const { return dir_ + "/" + output_files::kOpenFace; }
  std::string marker_path() const { return dir_ + "/" + output_files::kRunMarker; }
  // Null when the output runs no analytics.
  const SessionAnalytics* analytics() const { return analytics_.get(); }
  SessionAnalytics* analytics() { return analytics_.get(); }
  // Called with each row once it is in poses.csv; `processed` is false for the rows of
  // missing frames (gazeflow live publishes every row).
  void set_row_listener(std::function<void(const PoseRow&, bool processed)> f) {
    on_row_ = std::move(f);
  }

  int frames() const { return frames_; }
  int frames_with_pose() const { return with_pose_; }
  int missing_frames() const { return missing_; }
  // First row with model_created (-1 before).
  int init_frame() const { return init_frame_; }
  // Rows with a pose over rows from the first model creation on; NaN before it.
  double success_rate_after_init() const;
  TrackerState last_state() const { return last_state_; }

 private:
  Status take_marker();
  void release_marker();
  Status write_row(const PoseRow& row, bool success, bool processed);

  std::string dir_;
  double fps_ = 30;
  int marker_fd_ = -1;
  bool committed_ = false;
  PosesWriter writer_;
  OpenFaceWriter openface_;  // open with --export openface
  std::unique_ptr<SessionAnalytics> analytics_;
  std::function<void(const PoseRow&, bool)> on_row_;
  int frames_ = 0, with_pose_ = 0, missing_ = 0, last_frame_ = -1;
  int init_frame_ = -1, after_init_ = 0, with_pose_after_init_ = 0;
  TrackerState last_state_ = TrackerState::kInitialising;
};

}  // namespace gazeflow
