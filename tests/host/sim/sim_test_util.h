// Helpers of the simulator tests: reduced-resolution options and marker blob location.
#pragma once
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "host/sim/sim_options.h"

namespace gazeflow::test {

// The thesis rig scaled down by `factor` (focal and image size together).
inline SimOptions reduced_options(const char* scenario, double factor) {
  SimOptions o;
  o.scenario = scenario;
  o.width = static_cast<int>(1392 / factor);
  o.height = static_cast<int>(1040 / factor);
  o.focal_px = 1400 / factor;
  return o;
}

// Intensity-weighted centroids of the blobs of (with - without) above `threshold`.
inline std::vector<cv::Point2d> blob_centroids(const cv::Mat& with, const cv::Mat& without,
                                               int threshold = 20) {
  cv::Mat diff;
  cv::subtract(with, without, diff, cv::noArray(), CV_32F);
  cv::Mat mask = diff > threshold, labels;
  const int n = cv::connectedComponents(mask, labels, 8, CV_32S);
  std::vector<cv::Point3d> acc(n, cv::Point3d(0, 0, 0));
  for (int y = 0; y < diff.rows; ++y)
    for (int x = 0; x < diff.cols; ++x) {
      const int l = labels.at<int>(y, x);
      const double w = diff.at<float>(y, x);
      if (l > 0 && w > 0) acc[l] += cv::Point3d(w * x, w * y, w);
    }
  std::vector<cv::Point2d> out;
  for (int l = 1; l < n; ++l)
    if (acc[l].z > 0) out.emplace_back(acc[l].x / acc[l].z, acc[l].y / acc[l].z);
  return out;
}

}  // namespace gazeflow::test
