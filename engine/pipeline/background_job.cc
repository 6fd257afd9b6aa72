// Claim-once execution of a background job.
#include "engine/pipeline/background_job.h"

namespace gazeflow {

bool BackgroundJob::claim() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (state_ != State::kQueued) return false;
  state_ = State::kRunning;
  return true;
}

void BackgroundJob::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = State::kDone;
  }
  done_cv_.notify_all();
}

void BackgroundJob::run() {
  if (!claim()) return;
  execute();
  finish();
}

void BackgroundJob::wait() {
  if (claim()) {
    execute();
    finish();
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_cv_.wait(lock, [this] { return state_ == State::kDone; });
}

bool BackgroundJob::done() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_ == State::kDone;
}

}  // namespace gazeflow
