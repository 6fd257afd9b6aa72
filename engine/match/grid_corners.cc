// Grid Harris corners.
#include "engine/match/grid_corners.h"

#include <opencv2/imgproc.hpp>

namespace gazeflow {

std::vector<cv::Point2f> grid_corners(const cv::Mat& img, const cv::Rect& box, int cells,
                                      int per_cell, const cv::Mat& mask) {
  std::vector<cv::Point2f> out;
  const cv::Rect clipped = box & cv::Rect(0, 0, img.cols, img.rows);
  for (int gy = 0; gy < cells; ++gy) {
    for (int gx = 0; gx < cells; ++gx) {
      const cv::Rect cell(clipped.x + clipped.width * gx / cells,
                          clipped.y + clipped.height * gy / cells, clipped.width / cells,
                          clipped.height / cells);
      if (cell.width < 8 || cell.height < 8) continue;
      if (!mask.empty() && cv::countNonZero(mask(cell)) == 0) continue;
      std::vector<cv::Point2f> pts;
      const cv::Mat cell_mask = mask.empty() ? cv::Mat() : mask(cell);
      cv::goodFeaturesToTrack(img(cell), pts, per_cell, 0.01, 5, cell_mask, 3, true, 0.04);
      for (const auto& p : pts) out.emplace_back(p.x + cell.x, p.y + cell.y);
    }
  }
  return out;
}

}  // namespace gazeflow
