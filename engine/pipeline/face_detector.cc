// Viola-Jones via OpenCV's Haar cascade, on a downscaled image for speed.
#include "engine/pipeline/face_detector.h"

#include <opencv2/imgproc.hpp>

namespace gazeflow {

Status FaceDetector::Create(const std::string& path, int downscale,
                            std::unique_ptr<FaceDetector>* out) {
  std::unique_ptr<FaceDetector> d(new FaceDetector());
  try {
    if (!d->cascade_.load(path)) return Status::Error(path + ": cannot load the face cascade");
  } catch (const cv::Exception&) {
    return Status::Error(path + ": not a valid cascade file");
  }
  d->downscale_ = std::max(1, downscale);
  *out = std::move(d);
  return Status::Ok();
}

std::optional<cv::Rect> FaceDetector::detect(const cv::Mat& grey) {
  cv::Mat small;
  if (downscale_ > 1)
    cv::resize(grey, small, cv::Size(grey.cols / downscale_, grey.rows / downscale_), 0, 0,
               cv::INTER_AREA);
  else
    small = grey;
  // No histogram equalisation: on the dim IR frames (§1.5) it amplifies the noise and the
  // cascade then misses the face; the cascade's own normalisation handles the low mean.
  std::vector<cv::Rect> faces;
  cascade_.detectMultiScale(small, faces, 1.1, 4, 0, cv::Size(40, 40));
  if (faces.empty()) return std::nullopt;
  const cv::Rect best = *std::max_element(faces.begin(), faces.end(), [](const auto& a, const auto& b) {
    return a.area() < b.area();
  });
  const int s = downscale_;
  return cv::Rect(best.x * s, best.y * s, best.width * s, best.height * s);
}

std::optional<FaceBoxes> FaceDetector::detect_stereo(const cv::Mat& right, const cv::Mat& left,
                                                     int widen_px) {
  auto r = detect(right);
  if (!r) return std::nullopt;
  auto l = detect(left);
  if (!l) return std::nullopt;
  FaceBoxes b;
  b.right_detected = *r;
  b.left_detected = *l;
  b.right = cv::Rect(r->x - widen_px, r->y, r->width + widen_px, r->height) &
            cv::Rect(0, 0, right.cols, right.rows);
  b.left = cv::Rect(l->x, l->y, l->width + widen_px, l->height) & cv::Rect(0, 0, left.cols, left.rows);
  return b;
}

}  // namespace gazeflow
