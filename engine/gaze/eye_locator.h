// Eye features at model creation (§6.1.1) in one camera image: both eyes inside the face
// box, each with its pupil centre and corners. The thesis used STASM, which is not packaged:
// OpenCV's eye cascade finds each eye, the darkest region of that side of the upper face
// stands in where it finds none, the pupil comes from the same hat-transform projections the
// tracker uses (§6.1.3), and the corners are the outermost Harris corners on the pupil's row.
#pragma once
#include <memory>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "base/status.h"
#include "engine/gaze/gaze_options.h"
#include "kernels/projections.h"

namespace gazeflow {

// One eye in one image. Side 0 is the subject's right eye, which the cameras see on the
// image's left.
struct EyeFeatures2d {
  bool found = false;
  bool from_cascade = false;   // else the darkest-region cue
  cv::Point2d pupil{0, 0};
  bool corners = false;        // both corners found
  cv::Point2d inner{0, 0}, outer{0, 0};
  double aperture_px = 0;      // corner to corner (estimated from the eye box without corners)
};

// Fits the pupil of an eye of aperture `aperture_px` with `passes` windows of
// options.window_* re-centred on each fit, from `centre` (§6.1.3); the kernel computes the
// projections. ok = false when the fit fails.
Status fit_pupil_in_image(const cv::Mat& gray, cv::Point2d centre, double aperture_px,
                          const GazeOptions& options, int passes, ProjectionKernel& kernel,
                          bool* ok, cv::Point2d* pupil);

class EyeLocator {
 public:
  static Status Create(const GazeOptions& options, std::unique_ptr<EyeLocator>* out);

  // Both eyes of the face in `face` (a box around the face in this image).
  Status locate(const cv::Mat& gray, const cv::Rect& face, ProjectionKernel& kernel,
                EyeFeatures2d eyes[2]);

 private:
  explicit EyeLocator(const GazeOptions& o) : options_(o) {}
  GazeOptions options_;
  cv::CascadeClassifier cascade_;
};

}  // namespace gazeflow
