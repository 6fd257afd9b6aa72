// A live session's frames (gazeflow live, docs/live.md): pushed by a capture thread, taken by
// the session graph when the session has room. A bounded queue that drops its oldest frame
// when full, so a rig that tracking cannot keep up with never builds a backlog; drops counted.
#pragma once
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>

#include "base/status.h"
#include "engine/pipeline/stereo_frame.h"

namespace gazeflow {

class FrameFeed {
 public:
  // Frames waiting for the graph, at least 1: the newest `capacity` are kept.
  explicit FrameFeed(int capacity = 1);
  FrameFeed(const FrameFeed&) = delete;
  FrameFeed& operator=(const FrameFeed&) = delete;

  // Capture side, any thread. Ignored after close().
  void push(StereoFrame frame);
  // End of the stream: Ok, or why it ended (a camera error). Queued frames still go through.
  void close(Status why = Status::Ok());

  // Graph side. `on_change` is called after each push and the close, on the caller's thread
  // and never twice at once; set_listener returns only when no call of the old one runs.
  void set_listener(std::function<void()> on_change);
  // The oldest queued frame; false when none, with *closed (and *why) once closed and empty.
  bool pop(StereoFrame* frame, bool* closed, Status* why);

  int64_t pushed() const;
  int64_t dropped() const;  // pushed but overwritten before the graph took them
  int queued() const;

 private:
  void notify();

  const size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<StereoFrame> frames_;
  bool closed_ = false;
  Status why_;
  int64_t pushed_ = 0, dropped_ = 0;
  std::mutex listener_mutex_;  // held while the listener runs
  std::function<void()> listener_;
};

}  // namespace gazeflow
