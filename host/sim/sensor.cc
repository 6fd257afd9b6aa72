// Sensor noise and defocus.
#include "host/sim/sensor.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace gazeflow {
namespace {

uint64_t splitmix(uint64_t* s) {
  uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

uint64_t mix_seed(uint64_t seed, uint64_t a, uint64_t b) {
  uint64_t s = seed * 0x2545F4914F6CDD1Dull + a * 0x9E3779B97F4A7C15ull + b * 0xC2B2AE3D27D4EB4Full;
  return splitmix(&s);
}

Sensor::Sensor(double noise_scale) : scale_(noise_scale), gauss_(65536) {
  for (int i = 0; i <= 256; ++i)
    sigma_[i] = static_cast<float>(noise_scale * std::sqrt(0.12 * i + 2.0));
  std::mt19937 rng(0x5EED);
  std::normal_distribution<float> n(0.f, 1.f);
  for (auto& g : gauss_) g = n(rng);
}

void Sensor::expose(const cv::Mat& grey, uint64_t seed, cv::Mat* out) const {
  out->create(grey.size(), CV_8U);
  uint64_t state = seed;
  for (int y = 0; y < grey.rows; ++y) {
    const float* in = grey.ptr<float>(y);
    uint8_t* o = out->ptr<uint8_t>(y);
    if (scale_ <= 0) {
      for (int x = 0; x < grey.cols; ++x)
        o[x] = static_cast<uint8_t>(std::clamp(in[x] + 0.5f, 0.f, 255.f));
      continue;
    }
    uint64_t bits = 0;
    for (int x = 0; x < grey.cols; ++x) {
      if ((x & 3) == 0) bits = splitmix(&state);
      const float v = in[x];
      const int level = static_cast<int>(std::clamp(v, 0.f, 256.f));
      const float noisy = v + sigma_[level] * gauss_[bits & 0xFFFF];
      bits >>= 16;
      o[x] = static_cast<uint8_t>(std::clamp(noisy + 0.5f, 0.f, 255.f));
    }
  }
}

double defocus_sigma_px(double depth, double focus, double aperture, double focal_px) {
  if (depth <= 0 || focus <= 0) return 0.45;
  const double blur = focal_px * aperture * std::abs(1.0 / focus - 1.0 / depth);
  return std::sqrt(0.45 * 0.45 + 0.0625 * blur * blur);
}

}  // namespace gazeflow
