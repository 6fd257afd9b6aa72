// Reads an image file as 8-bit grey, the way the session reader and the calibration need it.
// PNG goes through libpng's simplified API so that a corrupt file is a Status naming it
// (libpng's default handlers, which OpenCV's decoder uses, print to stderr instead).
#pragma once
#include <string>

#include <opencv2/core/mat.hpp>

#include "base/status.h"

namespace gazeflow {

// Colour is converted as cv::COLOR_BGR(A)2GRAY does, 16-bit scaled by 1/256, alpha dropped.
Status read_grey_image(const std::string& path, cv::Mat* grey);

// The same conversion of a decoded image (1-4 channels, 8 or 16 bit).
void to_grey(const cv::Mat& in, cv::Mat* out);

}  // namespace gazeflow
