// Epipolar curve sampling through the distorted projection, and its cover by small
// axis-aligned search windows for the multisize NCC stereo matcher (§4.1.2, eq. 4.7-4.9).
#include "engine/geometry/epipolar.h"

#include <algorithm>
#include <cmath>

#include "engine/geometry/projection.h"

namespace gazeflow {
namespace {

cv::Matx33d skew(const cv::Vec3d& t) { return {0, -t[2], t[1], t[2], 0, -t[0], -t[1], t[0], 0}; }

Camera other(Camera c) { return c == Camera::kRight ? Camera::kLeft : Camera::kRight; }

}  // namespace

cv::Matx33d essential_matrix(const StereoRig& rig) { return skew(rig.T) * rig.R; }

cv::Matx33d fundamental_matrix(const StereoRig& rig) {
  return rig.left.K.inv().t() * essential_matrix(rig) * rig.right.K.inv();
}

EpipolarCurve epipolar_curve(const StereoRig& rig, Camera source, const cv::Point2d& pixel,
                             double min_depth_mm, double max_depth_mm, int n_samples) {
  EpipolarCurve curve;
  if (n_samples < 2 || !(min_depth_mm > 0) || !(max_depth_mm >= min_depth_mm)) return curve;
  // The ray in the source camera's frame, moved to the right-camera frame per sample.
  const cv::Point2d n = undistort_to_normalized(intrinsics(rig, source), pixel);
  const cv::Matx33d right_from_source = source == Camera::kRight ? cv::Matx33d::eye() : rig.R.t();
  const cv::Vec3d origin = camera_centre(rig, source);
  const cv::Vec3d direction = right_from_source * cv::Vec3d(n.x, n.y, 1.0);
  const double inv_near = 1.0 / min_depth_mm, inv_far = 1.0 / max_depth_mm;
  curve.pixels.reserve(n_samples);
  curve.depth_mm.reserve(n_samples);
  for (int i = 0; i < n_samples; ++i) {
    const double z = 1.0 / (inv_near + (inv_far - inv_near) * i / (n_samples - 1));
    cv::Point2d px;
    if (!project(rig, other(source), origin + z * direction, &px)) continue;
    curve.pixels.push_back(px);
    curve.depth_mm.push_back(z);
  }
  return curve;
}

std::vector<cv::Rect> epipolar_search_windows(const StereoRig& rig, Camera source,
                                              const cv::Point2d& pixel,
                                              const EpipolarBandOptions& options) {
  std::vector<cv::Rect> windows;
  // Half of 7 px is 3.5, so a near-horizontal band always spans 7 integer rows.
  const double half_band = options.band_width_px / 2.0;
  if (options.band_width_px < 1 || options.max_window_size_px < options.band_width_px + 2)
    return windows;

  // Chords of ~`spacing` px between samples, each checked at its inverse-depth midpoint:
  // the curve (distortion bends it slightly) stays within its sagitta of the chords.
  const EpipolarCurve ends =
      epipolar_curve(rig, source, pixel, options.min_depth_mm, options.max_depth_mm, 2);
  if (ends.pixels.size() != 2) return windows;
  const double length = cv::norm(ends.pixels[1] - ends.pixels[0]);
  const double spacing =
      std::clamp((options.max_window_size_px - 1 - 2 * half_band) / 4, 0.25, 2.0);
  const int n_chords = std::clamp(static_cast<int>(std::ceil(length / spacing)), 1, 1 << 15);
  const EpipolarCurve curve = epipolar_curve(rig, source, pixel, options.min_depth_mm,
                                             options.max_depth_mm, 2 * n_chords + 1);
  std::vector<cv::Point2d> p;
  double deviation = 0;
  if (curve.pixels.size() == static_cast<size_t>(2 * n_chords + 1)) {
    for (int i = 0; i <= n_chords; ++i) p.push_back(curve.pixels[2 * i]);
    for (int i = 0; i < n_chords; ++i) {
      const cv::Point2d a = curve.pixels[2 * i], b = curve.pixels[2 * i + 2];
      const cv::Point2d m = curve.pixels[2 * i + 1], d = b - a;
      const double len = cv::norm(d);
      const double sagitta = len > 0 ? std::abs(d.cross(m - a)) / len : cv::norm(m - a);
      deviation = std::max(deviation, 2 * sagitta);  // x2: the midpoint only estimates the max
    }
  } else {
    // Samples were lost behind the other camera: bound by half the largest sample gap.
    p = curve.pixels;
    for (size_t i = 1; i < p.size(); ++i)
      deviation = std::max(deviation, cv::norm(p[i] - p[i - 1]) / 2);
  }
  if (p.empty()) return windows;
  const double margin = half_band + deviation + 1e-9;

  // A candidate centre c within half_band of the curve is within `margin` of a chord in x
  // and in y, so the bounding box of a run of samples grown by `margin` holds the band.
  const cv::Rect image(0, 0, rig.image_width, rig.image_height);
  auto emit = [&](double x0, double y0, double x1, double y1) {
    const int ix0 = static_cast<int>(std::ceil(x0 - margin));
    const int iy0 = static_cast<int>(std::ceil(y0 - margin));
    const int ix1 = static_cast<int>(std::floor(x1 + margin));
    const int iy1 = static_cast<int>(std::floor(y1 + margin));
    cv::Rect r(ix0, iy0, ix1 - ix0 + 1, iy1 - iy0 + 1);
    if (!image.empty()) r &= image;
    if (!r.empty()) windows.push_back(r);
  };
  const double max_extent = options.max_window_size_px - 1 - 2 * margin;
  double x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
  for (size_t i = 1; i < p.size(); ++i) {
    const double nx0 = std::min(x0, p[i].x), nx1 = std::max(x1, p[i].x);
    const double ny0 = std::min(y0, p[i].y), ny1 = std::max(y1, p[i].y);
    if (nx1 - nx0 > max_extent || ny1 - ny0 > max_extent) {
      emit(x0, y0, x1, y1);
      // The next run starts at the last sample of this one so the cover has no gap.
      x0 = std::min(p[i - 1].x, p[i].x), x1 = std::max(p[i - 1].x, p[i].x);
      y0 = std::min(p[i - 1].y, p[i].y), y1 = std::max(p[i - 1].y, p[i].y);
    } else {
      x0 = nx0, x1 = nx1, y0 = ny0, y1 = ny1;
    }
  }
  emit(x0, y0, x1, y1);
  return windows;
}

}  // namespace gazeflow
