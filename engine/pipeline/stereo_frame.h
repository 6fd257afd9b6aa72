// One synchronised stereo frame as the pipeline sees it: 8-bit grey images of both cameras.
#pragma once
#include <opencv2/core.hpp>

namespace gazeflow {

struct StereoFrame {
  int index = 0;      // frame number in the session
  double time_s = 0;  // index / fps for recorded sessions
  cv::Mat right;      // CV_8UC1, the reference camera
  cv::Mat left;       // CV_8UC1
};

}  // namespace gazeflow
