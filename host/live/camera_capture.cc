// Stereo capture from two cv::VideoCapture sources.
#include "host/live/camera_capture.h"

#include <cmath>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "host/io/rig_yaml.h"
#include "host/live/replay_capture.h"

namespace gazeflow {
namespace {

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

}  // namespace

std::unique_ptr<RigCapture> make_rig_capture(const RigSpec& spec) {
  if (spec.kind == RigSpec::Kind::kCameras) return std::make_unique<CameraCapture>(spec);
  return std::make_unique<ReplayCapture>(spec);
}

Status CameraCapture::open_camera(Camera* c, const std::string& which) {
  std::error_code ec;
  c->is_file = std::filesystem::is_regular_file(c->source, ec);
  bool ok = false;
  try {
    ok = all_digits(c->source) ? c->cap.open(std::stoi(c->source), cv::CAP_ANY)
                               : c->cap.open(c->source, cv::CAP_ANY);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok || !c->cap.isOpened())
    return Status::Error(which + " camera '" + c->source + "': cannot open it");
  c->file_fps = c->is_file ? c->cap.get(cv::CAP_PROP_FPS) : 0;
  return Status::Ok();
}

Status CameraCapture::open() {
  if (Status s = load_rig(spec_.calibration, &rig_); !s.ok()) return s;
  cams_[0].source = spec_.right;
  cams_[1].source = spec_.left;
  if (Status s = open_camera(&cams_[0], "right"); !s.ok()) return Status::Error(spec_.argument + ": " + s.message());
  if (Status s = open_camera(&cams_[1], "left"); !s.ok()) return Status::Error(spec_.argument + ": " + s.message());
  return Status::Ok();
}

void CameraCapture::start(Deliver deliver, End end) {
  deliver_ = std::move(deliver);
  end_ = std::move(end);
  t0_ = LiveClock::now();
  for (int c = 0; c < 2; ++c) threads_[c] = std::thread([this, c] { run_camera(c); });
}

void CameraCapture::stop() {
  stopping_ = true;
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  ended(Status::Ok());
}

int64_t CameraCapture::unpaired() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pairer_.unpaired();
}

void CameraCapture::ended(const Status& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (end_called_ || !end_) return;
  end_called_ = true;
  stopping_ = true;  // one camera ending ends the pair
  end_(s);
}

void CameraCapture::run_camera(int cam) {
  Camera& c = cams_[cam];
  const char* which = cam == 0 ? "right" : "left";
  const double fps = c.file_fps > 0 ? c.file_fps : rig_.fps;
  int64_t n = 0;
  cv::Mat image, grey;
  while (!stopping_) {
    double t = 0;
    if (c.is_file) {  // played at its own frame rate
      const auto due = t0_ + std::chrono::duration_cast<LiveClock::duration>(
                                 std::chrono::duration<double>(n / fps));
      std::this_thread::sleep_until(due);
      t = n / fps;
    }
    bool got = false;
    try {
      got = c.cap.read(image) && !image.empty();
    } catch (const cv::Exception&) {
      got = false;
    }
    if (!got) {
      if (c.is_file) {  // the end of the recording: the pair ends when both files have
        if (++files_done_ == 2) ended(Status::Ok());
        return;
      }
      // A live device that stopped: the rig shows as stalled; try to reopen it every second.
      for (int i = 0; i < 10 && !stopping_; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!stopping_) (void)open_camera(&c, which);  // still failing: the next loop retries
      continue;
    }
    const auto captured = LiveClock::now();
    if (!c.is_file) t = std::chrono::duration<double>(captured - t0_).count();
    ++n;
    if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
    else grey = image;
    if (grey.cols != rig_.image_width || grey.rows != rig_.image_height) {
      ended(Status::Error(spec_.argument + ": " + which + " camera '" + c.source + "' gives " +
                          std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                          " images, the calibration says " + std::to_string(rig_.image_width) + "x" +
                          std::to_string(rig_.image_height)));
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (end_called_) return;
    StereoPairer::Pair pair;
    if (!pairer_.add(cam, t, grey.clone(), &pair)) continue;
    StereoFrame f;
    f.index = std::max(last_index_ + 1, static_cast<int>(std::lround(pair.time_s * rig_.fps)));
    last_index_ = f.index;
    f.time_s = pair.time_s;
    f.right = std::move(pair.right);
    f.left = std::move(pair.left);
    deliver_(std::move(f), captured);
  }
}

}  // namespace gazeflow
