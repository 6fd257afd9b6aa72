// Eye cascade / darkest region, pupil fit and corners at model creation (§6.1.1).
#include "engine/gaze/eye_locator.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "engine/gaze/pupil_fit.h"

namespace gazeflow {

Status fit_pupil_in_image(const cv::Mat& gray, cv::Point2d centre, double ap,
                          const GazeOptions& o, int passes, ProjectionKernel& kernel, bool* ok,
                          cv::Point2d* pupil) {
  *ok = false;
  const cv::Size size(std::max(5, cvRound(o.window_width * ap)),
                      std::max(5, cvRound(o.window_height * ap)));
  for (int p = 0; p < passes; ++p) {
    const cv::Rect w(cvRound(centre.x - size.width / 2.0), cvRound(centre.y - size.height / 2.0),
                     size.width, size.height);
    const EyePatch patch = preprocess_eye(gray, w, cvRound(o.glint * ap),
                                          o.pupil_fraction * size.area());
    if (patch.image.empty()) return Status::Ok();
    const cv::Mat images[1] = {patch.image};
    const ProjectionJob jobs[1] = {{0, cv::Rect(0, 0, patch.image.cols, patch.image.rows)}};
    ProjectionResult res[1];
    if (Status s = kernel.run(images, jobs, res); !s.ok()) return s;
    const PupilFit f = fit_pupil(res[0], cv::Point2d(patch.window.tl()));
    if (!f.ok) return Status::Ok();
    centre = f.centre;
    *pupil = f.centre;
    *ok = true;
  }
  return Status::Ok();
}

Status EyeLocator::Create(const GazeOptions& options, std::unique_ptr<EyeLocator>* out) {
  std::unique_ptr<EyeLocator> l(new EyeLocator(options));
  if (!l->cascade_.load(options.eye_cascade))
    return Status::Error("cannot load the eye cascade " + options.eye_cascade +
                         " (Debian package opencv-data)");
  *out = std::move(l);
  return Status::Ok();
}

Status EyeLocator::locate(const cv::Mat& gray, const cv::Rect& face_in, ProjectionKernel& kernel,
                          EyeFeatures2d eyes[2]) {
  eyes[0] = eyes[1] = EyeFeatures2d{};
  const cv::Rect face = face_in & cv::Rect(0, 0, gray.cols, gray.rows);
  if (face.width < 40 || face.height < 40) return Status::Ok();
  // The eyes lie in the upper half of a face box (brows above, nose below).
  const cv::Rect band(face.x, face.y + face.height / 8, face.width, face.height * 3 / 7);
  std::vector<cv::Rect> found;
  cascade_.detectMultiScale(gray(band), found, 1.1, 3, 0, cv::Size(face.width / 8, face.width / 8),
                            cv::Size(face.width / 2, face.width / 2));
  const double mid = face.x + face.width / 2.0;
  for (int side = 0; side < 2; ++side) {
    // Side 0 (subject's right eye) is the image's left half.
    cv::Rect best;
    for (cv::Rect r : found) {
      r += band.tl();
      const double cx = r.x + r.width / 2.0;
      if ((side == 0) != (cx < mid)) continue;
      if (r.area() > best.area()) best = r;
    }
    EyeFeatures2d& e = eyes[side];
    e.from_cascade = best.area() > 0;
    if (!e.from_cascade) {
      // Darkest region of this side of the band, at roughly an iris' scale.
      const cv::Rect half = side == 0 ? cv::Rect(band.x, band.y, band.width / 2, band.height)
                                      : cv::Rect(band.x + band.width / 2, band.y,
                                                 band.width - band.width / 2, band.height);
      cv::Mat smooth;
      const int k = std::max(3, face.width / 12) | 1;
      cv::blur(gray(half), smooth, {k, k});
      cv::Point lo;
      cv::minMaxLoc(smooth, nullptr, nullptr, &lo, nullptr);
      const int s = face.width / 4;
      best = cv::Rect(half.x + lo.x - s / 2, half.y + lo.y - s / 2, s, s);
    }
    // An eye box is about the aperture wide (the cascade's boxes run ~10 % wider); the
    // pupil is the darkest blob near its centre: a first fit over the box's middle, then
    // the tracking passes.
    const double aperture = 0.9 * best.width;
    const cv::Point2d box_centre(best.x + best.width / 2.0, best.y + best.height / 2.0);
    GazeOptions wide = options_;
    wide.window_width = 0.7 * best.width / aperture;
    wide.window_height = 0.45 * best.height / aperture;
    wide.pupil_fraction = options_.pupil_fraction * options_.window_width *
                          options_.window_height / (wide.window_width * wide.window_height);
    bool ok;
    cv::Point2d p;
    if (Status st = fit_pupil_in_image(gray, box_centre, aperture, wide, 1, kernel, &ok, &p);
        !st.ok())
      return st;
    if (!ok) continue;
    if (Status st = fit_pupil_in_image(gray, p, aperture, options_, options_.pupil_passes + 1,
                                       kernel, &ok, &e.pupil);
        !st.ok())
      return st;
    if (!ok) continue;
    e.found = true;
    e.aperture_px = aperture;
    // Corners: the outermost Harris corners near the pupil's row, one on each side of it.
    const cv::Rect row_band = cv::Rect(cvRound(e.pupil.x - 0.75 * aperture),
                                       cvRound(e.pupil.y - 0.2 * aperture),
                                       cvRound(1.5 * aperture), cvRound(0.4 * aperture)) &
                              cv::Rect(0, 0, gray.cols, gray.rows);
    if (row_band.width < 8 || row_band.height < 4) continue;
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(gray(row_band), corners, 40, 0.02, 2, cv::noArray(), 3, true, 0.04);
    double lo_x = e.pupil.x, hi_x = e.pupil.x;
    cv::Point2d lo_p, hi_p;
    for (const cv::Point2f& c0 : corners) {
      const cv::Point2d c(c0.x + row_band.x, c0.y + row_band.y);
      if (std::abs(c.x - e.pupil.x) < 0.3 * aperture || std::abs(c.x - e.pupil.x) > 0.7 * aperture)
        continue;
      if (c.x < lo_x) lo_x = c.x, lo_p = c;
      if (c.x > hi_x) hi_x = c.x, hi_p = c;
    }
    if (lo_x < e.pupil.x && hi_x > e.pupil.x) {
      e.corners = true;
      // The subject's right eye (image left): its inner corner is towards the nose, at +x.
      e.inner = side == 0 ? hi_p : lo_p;
      e.outer = side == 0 ? lo_p : hi_p;
      const double d = cv::norm(e.inner - e.outer);
      if (d > 0.6 * aperture && d < 1.3 * aperture) e.aperture_px = d;
    }
  }
  return Status::Ok();
}

}  // namespace gazeflow
