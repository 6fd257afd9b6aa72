// Epipolar geometry of the converged rig: the curve in one image of a pixel of the other
// over a depth range, and the 7-px search band around it cut into small NCC windows (§4.1.2).
#pragma once
#include <opencv2/core.hpp>
#include <vector>

#include "engine/geometry/projection.h"
#include "engine/geometry/stereo_rig.h"

namespace gazeflow {

// E = [T]x R: x_l^T E x_r = 0 for undistorted normalized coordinates of both cameras.
cv::Matx33d essential_matrix(const StereoRig& rig);

// F = K_l^-T E K_r^-1: x_l^T F x_r = 0 for undistorted pixels (undistort_pixel). The left
// epipolar line of right pixel x_r is F * (undistort_pixel(x_r), 1) in undistorted pixels.
cv::Matx33d fundamental_matrix(const StereoRig& rig);

// The other image's (distorted pixel) positions of the ray of a `source`-image pixel,
// sampled uniformly in inverse depth (image position is close to linear in 1/z) between
// two depths measured along the source camera's optical axis (z in its frame).
struct EpipolarCurve {
  std::vector<cv::Point2d> pixels;  // in the image of the camera that is not `source`
  std::vector<double> depth_mm;     // source-camera z of each sample
};

// n_samples >= 2; samples that fall behind the other camera are left out.
EpipolarCurve epipolar_curve(const StereoRig& rig, Camera source, const cv::Point2d& pixel,
                             double min_depth_mm, double max_depth_mm, int n_samples);

struct EpipolarBandOptions {
  double min_depth_mm = 400;    // nearest face the search allows (source-camera z)
  double max_depth_mm = 1500;   // farthest
  int band_width_px = 7;        // band across the line, px (thesis §4.1.2: seven pixels)
  int max_window_size_px = 64;  // longest side of one window, px (keeps NCC jobs small)
};

// Axis-aligned windows of candidate centres (the NccJob::window of kernels/ncc.h) in the
// other image whose union contains every pixel within band_width_px / 2 of the epipolar
// curve of `pixel` for depths in [min_depth_mm, max_depth_mm]. Windows follow the curve in
// order (near to far), overlap by a few pixels, and are clipped to the image when the rig
// has a size. Invalid options (depth range empty or not positive, band < 1, window side
// < band + 2) give no window. kRight -> windows in the left image (stereo matching),
// kLeft -> windows in the right image (its consistency check).
std::vector<cv::Rect> epipolar_search_windows(const StereoRig& rig, Camera source,
                                              const cv::Point2d& pixel,
                                              const EpipolarBandOptions& options = {});

}  // namespace gazeflow
