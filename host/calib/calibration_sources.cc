// Image-glob and video-frame sources of calibration pairs.
#include "host/calib/calibration_sources.h"

#include <glob.h>

#include <algorithm>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "host/io/grey_image.h"

namespace gazeflow {
namespace {

// Sessions are FFmpeg-readable (docs/formats.md); asking FFmpeg directly also spares the user
// the other backends' messages about a file they cannot read. Any backend is tried only
// when this OpenCV has no FFmpeg.
bool open_video(const std::string& path, cv::VideoCapture* cap) {
  if (cv::videoio_registry::hasBackend(cv::CAP_FFMPEG)) return cap->open(path, cv::CAP_FFMPEG);
  return cap->open(path, cv::CAP_ANY);
}

}  // namespace

Status glob_sorted(const std::string& pattern, std::vector<std::string>* files) {
  files->clear();
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) files->emplace_back(g.gl_pathv[i]);
  ::globfree(&g);
  if (rc == GLOB_NOMATCH || (rc == 0 && files->empty()))
    return Status::Error(pattern + ": no file matches");
  if (rc != 0) return Status::Error(pattern + ": cannot expand the pattern");
  std::sort(files->begin(), files->end());
  return Status::Ok();
}

Status add_image_pairs(const std::string& left_glob, const std::string& right_glob,
                       BoardObservations* obs) {
  std::vector<std::string> left, right;
  Status s;
  if (!(s = glob_sorted(left_glob, &left))) return s;
  if (!(s = glob_sorted(right_glob, &right))) return s;
  if (left.size() != right.size())
    return Status::Error(left_glob + " matches " + std::to_string(left.size()) + " files but " +
                         right_glob + " matches " + std::to_string(right.size()));
  for (size_t i = 0; i < left.size(); ++i) {
    cv::Mat l, r;
    if (!(s = read_grey_image(left[i], &l))) return s;
    if (!(s = read_grey_image(right[i], &r))) return s;
    if (!(s = obs->add(left[i], l, right[i], r))) return s;
  }
  return Status::Ok();
}

Status add_video_pairs(const std::string& left_video, const std::string& right_video, int every,
                       BoardObservations* obs, double* fps) {
  if (every < 1) return Status::Error("--every must be >= 1");
  // Checked first so that a mistyped name gives one line, not every videoio backend's
  // complaints about it.
  for (const auto* v : {&left_video, &right_video})
    if (!std::filesystem::is_regular_file(*v)) return Status::Error(*v + ": no such file");
  cv::VideoCapture left, right;
  if (!open_video(left_video, &left)) return Status::Error(left_video + ": cannot open video");
  if (!open_video(right_video, &right))
    return Status::Error(right_video + ": cannot open video");
  *fps = right.get(cv::CAP_PROP_FPS);
  if (!(*fps > 0)) *fps = 0;
  cv::Mat l, r;
  Status s;
  for (int frame = 0;; ++frame) {
    // Decode every frame of both streams so they stay in step, even where unused.
    if (!left.read(l) || !right.read(r)) break;
    if (frame % every != 0) continue;
    const std::string tag = std::string("#").append(std::to_string(frame));
    if (!(s = obs->add(left_video + tag, l, right_video + tag, r))) return s;
  }
  if (obs->pairs_seen() == 0)
    return Status::Error(left_video + ": no frame could be read from the videos");
  return Status::Ok();
}

}  // namespace gazeflow
