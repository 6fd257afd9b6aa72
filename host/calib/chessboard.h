// Chessboard corner detection for calibration: cv::findChessboardCorners refined by
// cv::cornerSubPix, the board's 3D corner grid, and the "COLSxROWS" board argument.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace gazeflow {

// Inner corners of `inner` (cols x rows) in row-major order, sub-pixel refined; false when
// the whole board is not found. Colour images are converted to grey first.
bool detect_chessboard(const cv::Mat& image, cv::Size inner, std::vector<cv::Point2f>* corners);

// The board's corners in its own plane (z = 0), in mm, in the order detect_chessboard gives.
std::vector<cv::Point3f> chessboard_object_points(cv::Size inner, double square_mm);

// Parses "9x6" (inner corners, columns x rows); false unless both are integers >= 2.
bool parse_board_size(const std::string& text, cv::Size* inner);

}  // namespace gazeflow
