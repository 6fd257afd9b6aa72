// Two cameras through cv::VideoCapture (V4L2 devices, video files played at their own frame
// rate, GStreamer pipelines, RTSP/HTTP streams), one thread each, paired by capture time
// (StereoPairer). A live device that stops delivering is reopened every second.
#pragma once
#include <atomic>
#include <mutex>
#include <thread>

#include <opencv2/videoio.hpp>

#include "host/live/rig_capture.h"
#include "host/live/stereo_pairer.h"

namespace gazeflow {

class CameraCapture final : public RigCapture {
 public:
  explicit CameraCapture(const RigSpec& spec)
      : spec_(spec), pairer_(spec.pair_tolerance_ms / 1000.0) {}
  ~CameraCapture() override { stop(); }

  Status open() override;  // rig.yml and both cameras; an error names the one that failed
  const StereoRig& rig() const override { return rig_; }
  void start(Deliver deliver, End end) override;
  void stop() override;
  int64_t unpaired() const override;

 private:
  struct Camera {
    std::string source;
    bool is_file = false;  // paced at its own frame rate, ends at its end
    double file_fps = 0;
    cv::VideoCapture cap;
  };
  static Status open_camera(Camera* c, const std::string& which);
  void run_camera(int cam);
  void ended(const Status& s);

  RigSpec spec_;
  StereoRig rig_;
  Camera cams_[2];  // right, left
  std::thread threads_[2];
  std::atomic<bool> stopping_{false};
  std::atomic<int> files_done_{0};  // cameras whose video file has ended
  mutable std::mutex mutex_;  // pairer, frame numbering, end
  StereoPairer pairer_;
  LiveClock::time_point t0_;
  int last_index_ = -1;
  bool end_called_ = false;
  Deliver deliver_;
  End end_;
};

}  // namespace gazeflow
