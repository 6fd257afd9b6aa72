// The chessboard corners seen in stereo pairs, collected one pair at a time from image
// files or video frames; pairs where either view misses the board are listed and skipped.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"

namespace gazeflow {

class BoardObservations {
 public:
  explicit BoardObservations(cv::Size inner) : inner_(inner) {}

  // Detects the board in both views. Errors (naming the view) when an image is empty or
  // its size differs from the first image added; a board missing in a view is not an error.
  Status add(const std::string& left_name, const cv::Mat& left, const std::string& right_name,
             const cv::Mat& right);

  cv::Size inner() const { return inner_; }
  cv::Size image_size() const { return image_size_; }
  int pairs_seen() const { return pairs_seen_; }
  // Per good pair, same order: corners in the right and left view, and the pair's name.
  const std::vector<std::vector<cv::Point2f>>& right() const { return right_; }
  const std::vector<std::vector<cv::Point2f>>& left() const { return left_; }
  const std::vector<std::string>& used() const { return used_; }
  // "name: board not found in the left view" for each skipped pair.
  const std::vector<std::string>& bad() const { return bad_; }

 private:
  Status check_size(const std::string& name, const cv::Mat& image);

  cv::Size inner_;
  cv::Size image_size_;
  std::string first_image_;
  int pairs_seen_ = 0;
  std::vector<std::vector<cv::Point2f>> right_, left_;
  std::vector<std::string> used_, bad_;
};

}  // namespace gazeflow
