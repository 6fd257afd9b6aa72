// Vertical profile of the eye's middle columns and the two lid margins at its strongest
// steps about the darkest row (lid_aperture.h).
#include "engine/gaze/lid_aperture.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace gazeflow {
namespace {

// The row of the profile's strongest step of sign `sign` (+1: brighter downwards) in
// [from, to], to a fraction of a row (parabola through the derivative's peak); NaN if none.
double strongest_step(const std::vector<double>& p, int from, int to, int sign, double* step) {
  from = std::max(from, 1), to = std::min(to, static_cast<int>(p.size()) - 2);
  int best = -1;
  double best_d = 0;
  auto d = [&](int y) { return sign * 0.5 * (p[y + 1] - p[y - 1]); };
  for (int y = from; y <= to; ++y)
    if (d(y) > best_d) best_d = d(y), best = y;
  *step = best_d;
  if (best < 0) return NAN;
  const double a = d(best - 1 >= 1 ? best - 1 : best), b = best_d,
               c = d(best + 1 <= static_cast<int>(p.size()) - 2 ? best + 1 : best);
  const double den = a - 2 * b + c;
  return best + (den < 0 ? std::clamp(0.5 * (a - c) / den, -0.5, 0.5) : 0.0);
}

}  // namespace

LidAperture measure_lid_aperture(const cv::Mat& gray, cv::Point2d centre, double R,
                                 const LidApertureOptions& o, double lower_from_y,
                                 double lower_held_y) {
  LidAperture out;
  if (gray.empty() || !(R >= 1.5)) return out;
  const int w = std::max(3, cvRound(2 * o.half_width * R) | 1);
  const int h = std::max(9, cvRound(2 * o.half_height * R) | 1);
  const cv::Rect inside(0, 0, gray.cols, gray.rows);
  if (!inside.contains(cv::Point(cvRound(centre.x - w / 2.0), cvRound(centre.y - h / 2.0))) ||
      !inside.contains(cv::Point(cvRound(centre.x + w / 2.0), cvRound(centre.y + h / 2.0))))
    return out;
  cv::Mat patch;
  cv::getRectSubPix(gray, {w, h}, cv::Point2f(static_cast<float>(centre.x), static_cast<float>(centre.y)),
                    patch, CV_32F);
  cv::Mat rows;
  cv::reduce(patch, rows, 1, cv::REDUCE_AVG, CV_32F);  // h x 1
  cv::GaussianBlur(rows, rows, {1, 0}, 0.01, o.smooth_sigma_px, cv::BORDER_REPLICATE);
  std::vector<double> p(h);
  for (int y = 0; y < h; ++y) p[y] = rows.at<float>(y);

  const int mid = h / 2;
  const int core = std::max(1, cvRound(o.core_half_height * R));
  int dark = mid;
  for (int y = std::max(0, mid - core); y <= std::min(h - 1, mid + core); ++y)
    if (p[y] < p[dark]) dark = y;
  // The margins are the steps from the dark inside to the lid skin: above the darkest row
  // the strongest brightening upwards, below it the strongest brightening downwards. Steps,
  // not levels: the skin above a shut lid and the skin below it differ in brightness, and a
  // light iris is brighter than a lash line.
  const int reach = std::max(2, cvRound(o.margin_reach * R));
  const int lower_reach = std::max(2, cvRound(o.lower_reach * R));
  // Window row y is image row centre.y - (h - 1) / 2 + y (getRectSubPix centres it there).
  const double row0 = centre.y - (h - 1) / 2.0;
  const int lower_from =
      std::isfinite(lower_from_y)
          ? std::clamp(static_cast<int>(std::ceil(lower_from_y + o.edge_clearance_px - row0)), dark, h - 1)
          : dark;
  double up_step = 0, low_step = 0;
  const double up = strongest_step(p, dark - reach, dark, -1, &up_step);
  double low;
  if (std::isfinite(lower_held_y) && !std::isnan(up)) {
    // The dark band below the upper margin: where the profile is back band_end_fraction of
    // the way to the lid skin above the margin.
    const int top = std::max(0, static_cast<int>(std::floor(up - o.skin_rows * R)));
    const double skin = *std::max_element(p.begin() + top, p.begin() + static_cast<int>(up) + 1);
    const double level = p[dark] + o.band_end_fraction * (skin - p[dark]);
    int y = dark;
    while (y + 1 < h && p[y + 1] < level) ++y;
    const double band_end =
        y + 1 < h ? y + std::clamp((level - p[y]) / std::max(1e-9, p[y + 1] - p[y]), 0.0, 1.0) : h - 1.0;
    // A thin band is a shut eye's lash band, wherever the lids meet; a wider one is a
    // narrowed aperture whose lower lid is where it was seen.
    low = band_end - up <= o.thin_band * R ? band_end : lower_held_y - row0;
    low = std::max(up, low);
    low_step = up_step;
  } else {
    low = strongest_step(p, lower_from, dark + lower_reach, +1, &low_step);
  }
  out.contrast = std::min(up_step, low_step);
  if (std::isnan(up) || std::isnan(low) || out.contrast < o.min_step) return out;
  out.upper_px = up - mid;
  out.lower_px = low - mid;
  out.aperture_px = std::max(0.0, low - up);
  out.ok = true;
  return out;
}

}  // namespace gazeflow
