// Real-time replay of a session held in memory.
#include "host/live/replay_capture.h"

#include <cmath>
#include <filesystem>

#include "host/io/session_reader.h"
#include "host/io/zones_yaml.h"

namespace gazeflow {

Status ReplayCapture::open() {
  SessionReader reader;
  if (Status s = reader.open(spec_.session_dir); !s.ok()) return s;
  rig_ = reader.rig();
  if (spec_.fps > 0) rig_.fps = spec_.fps;  // played at another rate than recorded
  if (!(rig_.fps > 0)) return Status::Error(spec_.session_dir + "/rig.yml: fps must be > 0");
  StereoFrame f;
  Status st;
  while (reader.next(&f, &st)) {
    right_.push_back(f.right);
    left_.push_back(f.left);
  }
  if (!st.ok()) return st;
  if (right_.empty()) return Status::Error(spec_.session_dir + ": the session has no frames");
  zones_ = default_cabin_zones();
  const std::string zones_path = spec_.session_dir + "/zones.yml";
  std::error_code ec;
  if (std::filesystem::exists(zones_path, ec))
    if (Status s = load_zones(zones_path, &zones_); !s.ok()) return s;
  return Status::Ok();
}

void ReplayCapture::start(Deliver deliver, End end) {
  thread_ = std::thread([this, deliver = std::move(deliver), end = std::move(end)] {
    loop(deliver, end);
  });
}

void ReplayCapture::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ReplayCapture::loop(Deliver deliver, End end) {
  const int n = static_cast<int>(right_.size());
  const int64_t period = n > 1 ? 2 * n - 2 : 1;  // forwards then backwards
  // Frames played over `repeat` passes (the first has n frames, each later one n - 1).
  const int64_t last =
      spec_.repeat > 0 ? (n > 1 ? int64_t(spec_.repeat) * (n - 1) + 1 : spec_.repeat) : -1;
  const double fps = rig_.fps;
  const auto t0 = LiveClock::now();
  for (int64_t k = 0; last < 0 || k < last; ++k) {
    const auto due = t0 + std::chrono::duration_cast<LiveClock::duration>(
                              std::chrono::duration<double>(k / fps));
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (wake_.wait_until(lock, due, [this] { return stopping_; })) break;
    }
    // A camera does not wait for its reader: ticks already past are frames that are gone
    // (unless late=wait asks for every frame).
    const double elapsed = std::chrono::duration<double>(LiveClock::now() - t0).count();
    if (const int64_t now_k = static_cast<int64_t>(std::floor(elapsed * fps));
        now_k > k && !spec_.wait_when_late) {
      if (last >= 0 && now_k >= last) break;
      k = now_k;
    }
    const double t = k / fps;
    if (spec_.stall_at_s >= 0 && t >= spec_.stall_at_s && t < spec_.stall_at_s + spec_.stall_for_s)
      continue;  // the injected stall: no frame
    int64_t pos = k % period;
    if (pos >= n) pos = period - pos;
    StereoFrame f;
    f.index = static_cast<int>(k);
    f.time_s = t;
    f.right = right_[pos];  // shared, read-only downstream
    f.left = left_[pos];
    deliver(std::move(f), LiveClock::now());
  }
  end(Status::Ok());
}

}  // namespace gazeflow
