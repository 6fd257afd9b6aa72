// Peak analysis of a combined ZNCC map r = sum_k r_k (eq. 4.7-4.8).
#include "kernels/ncc_peak.h"

#include <algorithm>
#include <limits>

namespace gazeflow {

cv::Rect clip_ncc_window(const cv::Rect& window, const cv::Size& image, int half) {
  const cv::Rect valid(half, half, image.width - 2 * half, image.height - 2 * half);
  if (valid.width <= 0 || valid.height <= 0) return {};
  return window & valid;
}

namespace {

// Vertex offset of the parabola through (-1, a), (0, b), (1, c), in [-0.5, 0.5].
float parabola_offset(float a, float b, float c) {
  const float den = a - 2 * b + c;
  if (!(den < 0)) return 0;  // not a strict maximum (flat or degenerate)
  return std::clamp(0.5f * (a - c) / den, -0.5f, 0.5f);
}

}  // namespace

void analyse_ncc_peak(const float* r, std::span<const float* const> per_size,
                      const cv::Rect& w, NccResult* out) {
  const int W = w.width, H = w.height;
  int best = 0;
  for (int i = 1; i < W * H; ++i)
    if (r[i] > r[best]) best = i;
  const int px = best % W, py = best / W;
  const float peak = r[best];
  out->peak = {w.x + px, w.y + py};
  out->score = peak;
  out->n_sizes = static_cast<int>(per_size.size());
  out->size_scores.fill(0);
  for (size_t k = 0; k < per_size.size(); ++k) out->size_scores[k] = per_size[k][best];

  float dx = 0, dy = 0;
  if (px > 0 && px < W - 1) dx = parabola_offset(r[best - 1], peak, r[best + 1]);
  if (py > 0 && py < H - 1) dy = parabola_offset(r[best - W], peak, r[best + W]);
  out->subpixel = {out->peak.x + dx, out->peak.y + dy};

  // Second peak: the best local maximum more than one pixel (Chebyshev) from the peak.
  float second = -std::numeric_limits<float>::infinity();
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (std::max(std::abs(x - px), std::abs(y - py)) <= 1) continue;
      const float v = r[y * W + x];
      if (v <= second) continue;
      bool is_max = true;
      for (int yy = std::max(0, y - 1); yy <= std::min(H - 1, y + 1) && is_max; ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(W - 1, x + 1); ++xx)
          if (r[yy * W + xx] > v) { is_max = false; break; }
      if (is_max) second = v;
    }
  }
  out->peak_ratio = second > 0 ? peak / second : std::numeric_limits<float>::infinity();
}

}  // namespace gazeflow
