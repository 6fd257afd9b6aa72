// Replays a recorded session directory in real time, from memory, at its rig's frame rate:
// forwards, then backwards, and so on (motion stays continuous), for sim:// rigs and for
// rehearsing a lab setup on recordings. Can inject a stall (no frames for a while).
#pragma once
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "host/live/rig_capture.h"

namespace gazeflow {

class ReplayCapture final : public RigCapture {
 public:
  explicit ReplayCapture(const RigSpec& spec) : spec_(spec) {}
  ~ReplayCapture() override { stop(); }

  Status open() override;  // reads every frame into memory
  const StereoRig& rig() const override { return rig_; }
  std::vector<Zone> zones() const override { return zones_; }
  void start(Deliver deliver, End end) override;
  void stop() override;

 private:
  void loop(Deliver deliver, End end);

  RigSpec spec_;
  StereoRig rig_;
  std::vector<Zone> zones_;
  std::vector<cv::Mat> right_, left_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
};

}  // namespace gazeflow
