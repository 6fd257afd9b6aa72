// Collecting stereo chessboard observations, with consistent corner order across views.
#include "host/calib/board_observations.h"

#include <algorithm>

#include "host/calib/chessboard.h"

namespace gazeflow {
namespace {

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

Status BoardObservations::check_size(const std::string& name, const cv::Mat& image) {
  if (image.empty()) return Status::Error(name + ": cannot read image");
  if (first_image_.empty()) {
    image_size_ = image.size();
    first_image_ = name;
    return Status::Ok();
  }
  if (image.size() != image_size_)
    return Status::Error(name + ": image is " + size_text(image.size()) + ", expected " +
                         size_text(image_size_) + " like " + first_image_);
  return Status::Ok();
}

Status BoardObservations::add(const std::string& left_name, const cv::Mat& left,
                              const std::string& right_name, const cv::Mat& right) {
  Status s;
  if (!(s = check_size(right_name, right))) return s;
  if (!(s = check_size(left_name, left))) return s;
  ++pairs_seen_;
  std::vector<cv::Point2f> r, l;
  const bool found_r = detect_chessboard(right, inner_, &r);
  const bool found_l = detect_chessboard(left, inner_, &l);
  const std::string name = left_name + " + " + right_name;
  if (!found_r || !found_l) {
    bad_.push_back(name + ": board not found in the " +
                   (!found_r && !found_l ? "left and right views"
                    : !found_r           ? "right view"
                                         : "left view"));
    return Status::Ok();
  }
  // A chessboard whose corner grid is symmetric under a half turn can be numbered from
  // either end; the cameras of a rig are nearly parallel, so the first-to-last corner
  // direction must agree between views. If not, renumber the left view.
  const cv::Point2f dr = r.back() - r.front(), dl = l.back() - l.front();
  if (dr.dot(dl) < 0) std::reverse(l.begin(), l.end());
  right_.push_back(std::move(r));
  left_.push_back(std::move(l));
  used_.push_back(name);
  return Status::Ok();
}

}  // namespace gazeflow
