// The camera sensor and lens: shot + read noise and 8-bit quantisation (seeded per frame and
// camera, so any frame renders identically on its own), and thin-lens defocus.
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace gazeflow {

class Sensor {
 public:
  // noise_scale 0 = noiseless. Noise variance (grey levels^2): scale^2 (0.12 I + 2.0), a
  // high-gain low-light sensor: shot noise grows with the signal, read noise floors it.
  explicit Sensor(double noise_scale);
  // grey: CV_32F grey levels; out: CV_8U of the same size.
  void expose(const cv::Mat& grey, uint64_t seed, cv::Mat* out) const;

 private:
  double scale_;
  float sigma_[257];
  std::vector<float> gauss_;  // 65536 standard normal samples
};

// Gaussian sigma (px) of the defocus blur of a point at `depth_mm` for a lens focused at
// `focus_mm` with aperture diameter `aperture_mm`: blur circle f_px A |1/z_f - 1/z|, sigma a
// quarter of it on top of a 0.45 px optical floor.
double defocus_sigma_px(double depth_mm, double focus_mm, double aperture_mm, double focal_px);

// A 64-bit mix of (seed, a, b), for per-frame random streams.
uint64_t mix_seed(uint64_t seed, uint64_t a, uint64_t b);

}  // namespace gazeflow
