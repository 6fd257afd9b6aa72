// Harris corners on a regular grid over an image region (§4.1.1), so that features cover a
// face evenly; used by model creation and by model extension (§5.4.1).
#pragma once
#include <vector>

#include <opencv2/core.hpp>

namespace gazeflow {

// Up to `per_cell` corners (goodFeaturesToTrack, Harris k = 0.04, quality 0.01, 5 px apart)
// in each of cells x cells cells of `box`; with a non-empty CV_8UC1 `mask` (image-sized)
// only where it is non-zero. Cells smaller than 8 px are skipped.
std::vector<cv::Point2f> grid_corners(const cv::Mat& image, const cv::Rect& box, int cells,
                                      int per_cell, const cv::Mat& mask = {});

}  // namespace gazeflow
