// In-place progress line for run/batch.
#include "host/run/progress_line.h"

#include <unistd.h>

namespace gazeflow {

bool ProgressLine::stderr_is_tty() { return ::isatty(STDERR_FILENO) == 1; }

int ProgressLine::add_session(int total_frames) {
  std::lock_guard<std::mutex> lock(mutex_);
  sessions_.push_back({total_frames, 0, TrackerState::kInitialising, false});
  return static_cast<int>(sessions_.size()) - 1;
}

void ProgressLine::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  start_ = std::chrono::steady_clock::now();
  last_draw_ = {};
}

void ProgressLine::update(int session, int frames_done, TrackerState state) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (session < 0 || session >= static_cast<int>(sessions_.size())) return;
  sessions_[session].done = frames_done;
  sessions_[session].state = state;
  draw_locked(false);
}

void ProgressLine::session_done(int session) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (session < 0 || session >= static_cast<int>(sessions_.size())) return;
  sessions_[session].finished = true;
  draw_locked(true);
}

void ProgressLine::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!enabled_ || last_width_ == 0) return;
  std::fprintf(out_, "\r%s\r", std::string(last_width_, ' ').c_str());
  std::fflush(out_);
  last_width_ = 0;
}

std::string ProgressLine::text() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return text_locked();
}

std::string ProgressLine::text_locked() const {
  int done = 0, total = 0, finished = 0, counts[kTrackerStates] = {};
  bool known = true;
  for (const Session& s : sessions_) {
    done += s.done;
    if (s.total < 0) known = false;
    else total += s.total;
    finished += s.finished;
    if (!s.finished) ++counts[static_cast<int>(s.state)];
  }
  const double t =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char buf[256];
  const std::string of_total = known ? "/" + std::to_string(total) : "";
  if (sessions_.size() == 1) {
    std::snprintf(buf, sizeof buf, "frame %d%s  %.1f fps  %s", done, of_total.c_str(),
                  t > 0 ? done / t : 0.0, tracker_state_name(sessions_[0].state));
  } else {
    std::snprintf(buf, sizeof buf,
                  "sessions %d/%zu done  frames %d%s  %.1f fps  tracking %d lost %d initialising %d",
                  finished, sessions_.size(), done, of_total.c_str(), t > 0 ? done / t : 0.0,
                  counts[static_cast<int>(TrackerState::kTracking)],
                  counts[static_cast<int>(TrackerState::kLost)] +
                      counts[static_cast<int>(TrackerState::kReacquiring)],
                  counts[static_cast<int>(TrackerState::kInitialising)]);
  }
  return buf;
}

void ProgressLine::draw_locked(bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  std::string line = text_locked();
  const size_t width = line.size();
  if (width < last_width_) line += std::string(last_width_ - width, ' ');  // erase leftovers
  std::fprintf(out_, "\r%s", line.c_str());
  std::fflush(out_);
  last_width_ = width;
}

}  // namespace gazeflow
