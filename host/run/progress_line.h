// The progress line of `gazeflow run/batch` on stderr: frames done/total, fps and tracker
// state, rewritten in place with '\r' (at most 10 times a second); silent when disabled
// (stderr is not a terminal).
#pragma once
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "engine/pipeline/frame_result.h"

namespace gazeflow {

class ProgressLine {
 public:
  ProgressLine(std::FILE* out, bool enabled) : out_(out), enabled_(enabled) {}
  // True when stderr is a terminal.
  static bool stderr_is_tty();

  // Registers a session (total frames, -1 when unknown); returns its index. Before start().
  int add_session(int total_frames);
  void start();
  // Thread-safe: the sinks of concurrent sessions call these.
  void update(int session, int frames_done, TrackerState state);
  void session_done(int session);
  // Clears the line so that what follows starts on a clean line.
  void finish();

  // The text of the line now (without '\r'), for tests.
  std::string text() const;

 private:
  std::string text_locked() const;
  void draw_locked(bool force);

  struct Session {
    int total = -1, done = 0;
    TrackerState state = TrackerState::kInitialising;
    bool finished = false;
  };
  std::FILE* out_;
  bool enabled_;
  mutable std::mutex mutex_;
  std::vector<Session> sessions_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  size_t last_width_ = 0;
};

}  // namespace gazeflow
