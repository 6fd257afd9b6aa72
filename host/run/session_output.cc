// Session output directory, poses.csv rows and the session's analytics.
#include "host/run/session_output.h"

#include <cmath>
#include <filesystem>
#include <system_error>

#include "host/run/pose_row.h"

namespace gazeflow {

Status SessionOutput::open(const std::string& dir,
                           const std::optional<AnalyticsSetup>& analytics) {
  namespace fs = std::filesystem;
  dir_ = dir;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create output directory: " + ec.message());
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + ": not a directory");
  if (Status s = writer_.open(poses_path()); !s.ok()) return s;
  analytics_.reset();
  if (!analytics) {
    // An events.csv left by an earlier run with analytics would not belong to these poses.
    fs::remove(events_path(), ec);
    if (ec) return Status::Error(events_path() + ": cannot remove stale file: " + ec.message());
    return Status::Ok();
  }
  analytics_ = std::make_unique<SessionAnalytics>();
  return analytics_->open(events_path(), analytics->options, analytics->tasks);
}

Status SessionOutput::write(const FrameResult& r) {
  if (Status s = writer_.write(to_pose_row(r)); !s.ok()) return s;
  ++frames_;
  with_pose_ += r.success;
  if (r.model_created && init_frame_ < 0) init_frame_ = r.frame;
  if (init_frame_ >= 0) {
    ++after_init_;
    with_pose_after_init_ += r.success;
  }
  last_state_ = r.state;
  return analytics_ ? analytics_->add(r) : Status::Ok();
}

Status SessionOutput::finish() { return analytics_ ? analytics_->finish() : Status::Ok(); }

double SessionOutput::success_rate_after_init() const {
  return after_init_ > 0 ? double(with_pose_after_init_) / after_init_ : std::nan("");
}

}  // namespace gazeflow
