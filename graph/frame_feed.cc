// Drop-oldest frame queue of a live session.
#include "graph/frame_feed.h"

#include <algorithm>
#include <utility>

namespace gazeflow {

FrameFeed::FrameFeed(int capacity) : capacity_(static_cast<size_t>(std::max(1, capacity))) {}

void FrameFeed::push(StereoFrame frame) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    ++pushed_;
    if (frames_.size() >= capacity_) {
      frames_.pop_front();
      ++dropped_;
    }
    frames_.push_back(std::move(frame));
  }
  notify();
}

void FrameFeed::close(Status why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    closed_ = true;
    why_ = std::move(why);
  }
  notify();
}

void FrameFeed::set_listener(std::function<void()> on_change) {
  std::lock_guard<std::mutex> lock(listener_mutex_);
  listener_ = std::move(on_change);
}

void FrameFeed::notify() {
  std::lock_guard<std::mutex> lock(listener_mutex_);
  if (listener_) listener_();
}

bool FrameFeed::pop(StereoFrame* frame, bool* closed, Status* why) {
  std::lock_guard<std::mutex> lock(mutex_);
  *closed = false;
  if (!frames_.empty()) {
    *frame = std::move(frames_.front());
    frames_.pop_front();
    return true;
  }
  if (closed_) {
    *closed = true;
    *why = why_;
  }
  return false;
}

int64_t FrameFeed::pushed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pushed_;
}
int64_t FrameFeed::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}
int FrameFeed::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(frames_.size());
}

}  // namespace gazeflow
