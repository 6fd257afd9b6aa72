// Square texture patches cut from an image around a (rounded) point: the T_i of the model
// (§4.2.2) and of re-registering (§5.2).
#pragma once
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace gazeflow {

// The side x side square centred exactly on `centre` (bilinear for a sub-pixel centre, so
// the texture's middle pixel is the feature and tracking it has no rounding offset); empty
// when it does not fit in the image.
inline cv::Mat cut_patch(const cv::Mat& image, const cv::Point2d& centre, int side) {
  const int h = side / 2;
  const cv::Rect r(cvFloor(centre.x) - h, cvFloor(centre.y) - h, side + 1, side + 1);
  if ((r & cv::Rect(0, 0, image.cols, image.rows)) != r) return {};
  if (centre.x == std::floor(centre.x) && centre.y == std::floor(centre.y))
    return image(cv::Rect(r.x, r.y, side, side)).clone();
  cv::Mat patch;
  cv::getRectSubPix(image, cv::Size(side, side), cv::Point2f(centre), patch);
  return patch;
}

}  // namespace gazeflow
