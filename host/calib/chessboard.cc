// Chessboard detection and board geometry.
#include "host/calib/chessboard.h"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace {

// cornerSubPix half-window as a fraction of the corner spacing, and its bounds in pixels.
constexpr double kSubPixHalfWindowFraction = 0.3;
constexpr int kMinHalfWindow = 3, kMaxHalfWindow = 11;

// Smallest distance between grid neighbours, px.
double min_spacing(const std::vector<cv::Point2f>& c, cv::Size inner) {
  double d = std::numeric_limits<double>::max();
  for (int y = 0; y < inner.height; ++y)
    for (int x = 0; x < inner.width; ++x) {
      const int i = y * inner.width + x;
      if (x + 1 < inner.width) d = std::min(d, static_cast<double>(cv::norm(c[i] - c[i + 1])));
      if (y + 1 < inner.height)
        d = std::min(d, static_cast<double>(cv::norm(c[i] - c[i + inner.width])));
    }
  return d;
}

}  // namespace

bool detect_chessboard(const cv::Mat& image, cv::Size inner, std::vector<cv::Point2f>* corners) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4)
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else
    grey = image;
  corners->clear();
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(grey, inner, *corners, flags)) return false;
  // The refinement window must stay inside the squares around a corner: a window that
  // reaches the next corner pulls the estimate off (OpenCV's fixed 11 px half-window costs
  // 1.2 px RMS on the far boards of its own stereo sample), so it is sized from the
  // smallest corner spacing seen in this view.
  const double spacing = min_spacing(*corners, inner);
  const int half = std::clamp(static_cast<int>(kSubPixHalfWindowFraction * spacing),
                              kMinHalfWindow, kMaxHalfWindow);
  cv::cornerSubPix(grey, *corners, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01));
  return true;
}

std::vector<cv::Point3f> chessboard_object_points(cv::Size inner, double square_mm) {
  std::vector<cv::Point3f> pts;
  pts.reserve(static_cast<size_t>(inner.area()));
  for (int r = 0; r < inner.height; ++r)
    for (int c = 0; c < inner.width; ++c)
      pts.emplace_back(static_cast<float>(c * square_mm), static_cast<float>(r * square_mm), 0.f);
  return pts;
}

bool parse_board_size(const std::string& text, cv::Size* inner) {
  const auto x = text.find_first_of("xX");
  if (x == std::string::npos) return false;
  const std::string a = text.substr(0, x), b = text.substr(x + 1);
  char* end = nullptr;
  const long cols = std::strtol(a.c_str(), &end, 10);
  if (a.empty() || *end) return false;
  const long rows = std::strtol(b.c_str(), &end, 10);
  if (b.empty() || *end) return false;
  if (cols < 2 || rows < 2 || cols > 1000 || rows > 1000) return false;
  *inner = cv::Size(static_cast<int>(cols), static_cast<int>(rows));
  return true;
}

}  // namespace gazeflow
