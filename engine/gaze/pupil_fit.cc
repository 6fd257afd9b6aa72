// Eye patch preprocessing and the Gaussian projection model (§6.1.3).
#include "engine/gaze/pupil_fit.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace gazeflow {

EyePatch preprocess_eye(const cv::Mat& gray, const cv::Rect& window, int glint_px,
                        double keep_px) {
  EyePatch out;
  const cv::Rect image(0, 0, gray.cols, gray.rows);
  const cv::Rect w = window & image;
  if (w.width < 3 || w.height < 3) return out;
  // The opening needs context beyond the window, or the border would read as dark.
  const int m = glint_px;
  const cv::Rect ctx = cv::Rect(w.x - m, w.y - m, w.width + 2 * m, w.height + 2 * m) & image;
  cv::Mat opened;
  const int g = std::max(3, glint_px) | 1;
  cv::morphologyEx(gray(ctx), opened, cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, {g, g}));
  const cv::Mat win = opened(w - ctx.tl());
  // The cut is a rank (what equalisation computes): the grey level below which about keep_px
  // pixels lie, whatever the lighting. A level shared by many pixels (a flat iris) joins only
  // if it does not overshoot by half.
  int hist[256] = {0};
  for (int y = 0; y < win.rows; ++y)
    for (const uint8_t* p = win.ptr<uint8_t>(y), *e = p + win.cols; p < e; ++p) ++hist[*p];
  const double keep = std::clamp(keep_px, 1.0, static_cast<double>(w.area()));
  int level = 0;
  double below = 0;
  for (; level < 256; ++level) {
    if (below + hist[level] >= keep) {
      if (below + hist[level] > 1.5 * keep && below > 0) --level;
      break;
    }
    below += hist[level];
  }
  cv::Mat mask = win <= std::min(level, 255);  // 255 / 0
  // The glint the opening left inside the pupil is a hole in the dark blob: fill holes
  // (everything the border's flood fill does not reach).
  cv::Mat padded;
  cv::copyMakeBorder(mask, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::floodFill(padded, cv::Point(0, 0), 128);
  mask.setTo(255, padded(cv::Rect(1, 1, w.width, w.height)) == 0);
  // The pupil is the largest dark blob (lash lines and corners are thinner).
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (!best || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  out.window = w;
  if (!best) return out;  // no pupil: a closed eye (or no eye)
  out.image = cv::Mat::zeros(w.size(), CV_8UC1);
  out.image.setTo(255, labels == best);
  return out;
}

GaussianFit fit_gaussian(std::span<const float> p, double floor_fraction) {
  GaussianFit g;
  if (p.size() < 3) return g;
  const auto [lo, hi] = std::minmax_element(p.begin(), p.end());
  if (!(*hi > *lo)) return g;
  const double floor = *lo + floor_fraction * (*hi - *lo);
  double s0 = 0, s1 = 0;
  for (size_t u = 0; u < p.size(); ++u) {
    const double w = std::max(0.0, p[u] - floor);
    s0 += w;
    s1 += w * u;
  }
  if (s0 <= 0) return g;
  g.mu = s1 / s0;  // eq. 6.4 on the normalised projection
  double s2 = 0;
  for (size_t u = 0; u < p.size(); ++u) {
    const double w = std::max(0.0, p[u] - floor);
    s2 += w * (u - g.mu) * (u - g.mu);
  }
  g.sigma = std::sqrt(s2 / s0);
  g.ok = true;
  return g;
}

double unclip_row_centre(std::span<const float> rows, int width, double mu) {
  // Row widths of the blob (the patch is a 0/255 mask, so a row mean is a width fraction).
  int top = -1, bottom = -1;
  float widest = 0;
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i] > 0) {
      if (top < 0) top = static_cast<int>(i);
      bottom = static_cast<int>(i);
      widest = std::max(widest, rows[i]);
    }
  if (top < 0) return mu;
  const double radius = 0.5 * widest / 255.0 * width;  // the widest row is a diameter
  const double height = bottom - top + 1;
  if (height >= 1.6 * radius) return mu;  // not clipped: the centroid stands
  // A lid cuts the disc with a wide straight edge; the free side tapers.
  const float wt = rows[top], wb = rows[bottom];
  const bool cut_below = wb >= 0.6f * widest && wt < 0.9f * wb;
  const bool cut_above = wt >= 0.6f * widest && wb < 0.9f * wt;
  if (cut_below) return top - 0.5 + radius;
  if (cut_above) return bottom + 0.5 - radius;
  return mu;
}

PupilFit fit_pupil(const ProjectionResult& r, cv::Point2d offset) {
  PupilFit f;
  if (r.rect.empty()) return f;
  const GaussianFit u = fit_gaussian(r.col_means);  // P_V(u), eq. 6.2
  GaussianFit v = fit_gaussian(r.row_means);        // P_H(v), eq. 6.1
  if (!u.ok || !v.ok) return f;
  v.mu = unclip_row_centre(r.row_means, static_cast<int>(r.col_means.size()), v.mu);
  // Index u is the pixel column r.rect.x + u; its centre is at +0 in OpenCV's convention.
  f.centre = {offset.x + r.rect.x + u.mu, offset.y + r.rect.y + v.mu};
  f.sigma_u = u.sigma;
  f.sigma_v = v.sigma;
  f.ok = true;
  return f;
}

}  // namespace gazeflow
