// Viola-Jones frontal face detection in both cameras (thesis §4.1, Fig. 4.2), with the
// detection box widened outwards so the whole face is inside the feature search area.
#pragma once
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "base/status.h"

namespace gazeflow {

struct FaceBoxes {
  cv::Rect right;  // widened to the left (the face's side the right camera sees less of)
  cv::Rect left;   // widened to the right
  cv::Rect right_detected;  // the detections themselves
  cv::Rect left_detected;
};

class FaceDetector {
 public:
  // Loads the cascade; an error names the file.
  static Status Create(const std::string& cascade_path, int downscale,
                       std::unique_ptr<FaceDetector>* out);

  // The largest frontal face in one grey image, or nothing.
  std::optional<cv::Rect> detect(const cv::Mat& grey);
  // Faces in both images, widened by `widen_px` (right box leftwards, left box rightwards,
  // Fig. 4.2) and clipped to the images; nothing unless both cameras see a face.
  std::optional<FaceBoxes> detect_stereo(const cv::Mat& right, const cv::Mat& left, int widen_px);

 private:
  FaceDetector() = default;
  cv::CascadeClassifier cascade_;
  int downscale_ = 1;
};

}  // namespace gazeflow
