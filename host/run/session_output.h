// One session's output directory: poses.csv written row by row as results arrive (flushed, so
// an interrupted run keeps its rows) and the counters summary.json reports.
#pragma once
#include <string>

#include "engine/pipeline/frame_result.h"
#include "host/io/poses_csv.h"
#include "base/status.h"

namespace gazeflow {

class SessionOutput {
 public:
  // Creates `dir` (mkdir -p) and dir/poses.csv with its header; errors name the path.
  Status open(const std::string& dir);
  // Appends r's row. Rows must come in frame order (the graph's sink guarantees it).
  Status write(const FrameResult& r);

  const std::string& dir() const { return dir_; }
  std::string poses_path() const { return dir_ + "/poses.csv"; }
  std::string summary_path() const { return dir_ + "/summary.json"; }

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
  int frames_ = 0, with_pose_ = 0;
  int init_frame_ = -1, after_init_ = 0, with_pose_after_init_ = 0;
  TrackerState last_state_ = TrackerState::kInitialising;
};

}  // namespace gazeflow
