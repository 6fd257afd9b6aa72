// Lattice value noise with a 3D integer hash.
#include "host/sim/procedural.h"

#include <cmath>
#include <cstdint>

namespace gazeflow {
namespace {

double lattice(int64_t x, int64_t y, int64_t z) {
  uint64_t h = static_cast<uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
               static_cast<uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
               static_cast<uint64_t>(z) * 0x165667B19E3779F9ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

double fade(double t) { return t * t * (3 - 2 * t); }

}  // namespace

double value_noise3(double x, double y, double z) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const int64_t ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy),
                iz = static_cast<int64_t>(fz);
  const double u = fade(x - fx), v = fade(y - fy), w = fade(z - fz);
  double c[2][2];
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      c[dz][dy] = lattice(ix, iy + dy, iz + dz) * (1 - u) + lattice(ix + 1, iy + dy, iz + dz) * u;
  const double c0 = c[0][0] * (1 - v) + c[0][1] * v, c1 = c[1][0] * (1 - v) + c[1][1] * v;
  return c0 * (1 - w) + c1 * w;
}

double fbm3(double x, double y, double z, int octaves) {
  double sum = 0, amp = 0.5, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * value_noise3(x, y, z);
    norm += amp;
    x *= 2.03, y *= 2.03, z *= 2.03;
    amp *= 0.5;
  }
  return sum / norm;
}

double smoothstep(double e0, double e1, double x) {
  const double t = x <= e0 ? 0.0 : x >= e1 ? 1.0 : (x - e0) / (e1 - e0);
  return t * t * (3 - 2 * t);
}

}  // namespace gazeflow
