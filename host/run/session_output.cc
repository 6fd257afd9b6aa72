// Session output directory as a transaction: marker, stale outputs removed, rows, summary last.
#include "host/run/session_output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "host/io/file_head.h"
#include "host/io/json.h"
#include "host/run/pose_row.h"

namespace gazeflow {
namespace fs = std::filesystem;

SessionOutput::~SessionOutput() {
  // A run that never committed leaves its marker: the directory is not a complete output.
  if (marker_fd_ >= 0) ::close(marker_fd_);
}

Status SessionOutput::take_marker() {
  const std::string path = marker_path();
  marker_fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);  // never a planted link
  if (marker_fd_ < 0) return Status::Error(path + ": cannot create run marker: " + std::strerror(errno));
  // The lock dies with the process, so a killed run never blocks the next one.
  if (::flock(marker_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(marker_fd_);
    marker_fd_ = -1;
    return Status::Error(dir_ + ": another gazeflow run is writing into this directory (" +
                         path + " is locked)");
  }
  const std::string text = "gazeflow run in progress, pid " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(marker_fd_, 0) != 0 ||
      ::pwrite(marker_fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    return Status::Error(path + ": cannot write run marker: " + std::strerror(errno));
  return Status::Ok();
}

void SessionOutput::release_marker() {
  if (marker_fd_ < 0) return;
  std::error_code ec;
  fs::remove(marker_path(), ec);  // before unlocking: no other run can see a stale marker
  ::close(marker_fd_);
  marker_fd_ = -1;
}

namespace {

// Whether `dir` is an earlier gazeflow run's output: its run marker, a poses.csv with our
// header, or a summary.json of ours. Only then may its output files be removed or replaced.
bool is_earlier_output(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir + "/" + output_files::kRunMarker, ec)) return true;
  if (file_first_line(dir + "/" + output_files::kPoses).rfind(kPosesHeader, 0) == 0) return true;
  json::Value summary;
  return json::parse_file(dir + "/" + output_files::kSummary, &summary).ok() &&
         summary.find("input") && summary.find("frames");
}

}  // namespace

Status check_output_dir_writable(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return Status::Ok();
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + ": not a directory");
  bool holds = false;
  std::string which;
  for (const char* name : {output_files::kPoses, output_files::kEvents, output_files::kSummary,
                           output_files::kEval, output_files::kOpenFace, output_files::kLive})
    if (fs::exists(fs::symlink_status(dir + "/" + name, ec)) && !holds) {
      holds = true;
      which = name;
    }
  if (holds && !is_earlier_output(dir))
    return Status::Error(dir + " holds a " + which +
                         " that no gazeflow run wrote: not overwritten (choose another output "
                         "directory)");
  return Status::Ok();
}

Status SessionOutput::open(const std::string& dir,
                           const std::optional<AnalyticsSetup>& analytics, double fps,
                           bool openface) {
  dir_ = dir;
  fps_ = fps > 0 ? fps : 30;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create output directory: " + ec.message());
  if (!fs::is_directory(dir, ec)) return Status::Error(dir + ": not a directory");
  // Before the marker: a marker of our own would make any directory look like ours.
  if (Status s = check_output_dir_writable(dir); !s.ok()) return s;
  if (Status s = take_marker(); !s.ok()) return s;
  // An earlier run's outputs never sit beside this run's: summary.json goes first, so that
  // from here on the directory reads as incomplete until commit().
  for (const char* name : {output_files::kSummary, output_files::kEval, output_files::kEvents,
                           output_files::kOpenFace}) {
    const std::string p = dir + "/" + name;
    fs::remove(p, ec);
    if (ec) return Status::Error(p + ": cannot remove the earlier run's file: " + ec.message());
  }
  if (Status s = writer_.open(poses_path()); !s.ok()) return s;
  if (openface)
    if (Status s = openface_.open(openface_path()); !s.ok()) return s;
  analytics_.reset();
  if (!analytics) return Status::Ok();
  analytics_ = std::make_unique<SessionAnalytics>();
  return analytics_->open(events_path(), analytics->options, analytics->tasks);
}

Status SessionOutput::write_row(const PoseRow& row, bool success, bool processed) {
  if (Status s = writer_.write(row); !s.ok()) return s;
  if (openface_.is_open())
    if (Status s = openface_.write(row); !s.ok()) return s;
  if (on_row_) on_row_(row, processed);
  ++frames_;
  with_pose_ += success;
  if (init_frame_ >= 0) {
    ++after_init_;
    with_pose_after_init_ += success;
  }
  return Status::Ok();
}

Status SessionOutput::write(const FrameResult& r) {
  for (int k = last_frame_ + 1; last_frame_ >= 0 && k < r.frame; ++k) {
    PoseRow gap;  // a missing frame: no pose
    gap.frame = k;
    gap.time_s = k / fps_;
    if (Status s = write_row(gap, false, false); !s.ok()) return s;
    ++missing_;
  }
  last_frame_ = r.frame;
  if (r.model_created && init_frame_ < 0) init_frame_ = r.frame;
  PoseRow row = to_pose_row(r);
  // The analytics first: the row carries the driver state after this frame.
  if (analytics_) {
    if (Status s = analytics_->add(r); !s.ok()) return s;
    row.state = driver_state_name(analytics_->state());
  }
  if (Status s = write_row(row, r.success, true); !s.ok()) return s;
  last_state_ = r.state;
  return Status::Ok();
}

Status SessionOutput::finish() { return analytics_ ? analytics_->finish() : Status::Ok(); }

Status SessionOutput::commit(const RunSummary& summary) {
  Status first = writer_.close();
  if (openface_.is_open()) {
    const Status e = openface_.close();
    if (first.ok()) first = e;
  }
  if (analytics_) {
    const Status e = analytics_->close();
    if (first.ok()) first = e;
  }
  if (Status s = write_summary(summary_path(), summary); !s.ok()) return first.ok() ? s : first;
  committed_ = true;
  release_marker();
  return first;
}

double SessionOutput::success_rate_after_init() const {
  return after_init_ > 0 ? double(with_pose_after_init_) / after_init_ : std::nan("");
}

}  // namespace gazeflow
