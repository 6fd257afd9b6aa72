// Peak analysis of a combined ZNCC map r = sum_k r_k (eq. 4.7-4.8) and of its partial sums.
#include "kernels/ncc_peak.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace gazeflow {

cv::Rect clip_ncc_window(const cv::Rect& window, const cv::Size& image, int half) {
  const cv::Rect valid(half, half, image.width - 2 * half, image.height - 2 * half);
  if (valid.width <= 0 || valid.height <= 0) return {};
  return window & valid;
}

float ncc_parabola_offset(float a, float b, float c) {
  const float den = a - 2 * b + c;
  if (!(den < 0)) return 0;  // not a strict maximum (flat or degenerate)
  return std::clamp(0.5f * (a - c) / den, -0.5f, 0.5f);
}

namespace {

// Sub-pixel position, in image coordinates, of the candidate (px, py) of map m (W x H).
cv::Point2f refine(const float* m, const cv::Rect& w, int px, int py) {
  const int W = w.width, H = w.height, i = py * W + px;
  float dx = 0, dy = 0;
  if (px > 0 && px < W - 1) dx = ncc_parabola_offset(m[i - 1], m[i], m[i + 1]);
  if (py > 0 && py < H - 1) dy = ncc_parabola_offset(m[i - W], m[i], m[i + W]);
  return {(w.x + px) + dx, (w.y + py) + dy};
}

// Argmax of `r`, its refinement, every size's score there and every size's own maximum
// within kNccSizePeakRadius of it (Fig. 4.10: for a correct match the sizes' maxima lie
// at the same place).
void analyse_sum(const float* r, std::span<const float* const> per_size, const cv::Rect& w,
                 NccPeak* out) {
  const int W = w.width, H = w.height;
  int best = 0;
  for (int i = 1; i < W * H; ++i)
    if (r[i] > r[best]) best = i;
  const int px = best % W, py = best / W;
  out->peak = {w.x + px, w.y + py};
  out->subpixel = refine(r, w, px, py);
  out->score = r[best];
  out->size_scores.fill(0);
  out->size_peaks.fill(cv::Point2f(-1, -1));
  const int R = kNccSizePeakRadius;
  for (size_t k = 0; k < per_size.size(); ++k) {
    const float* m = per_size[k];
    out->size_scores[k] = m[best];
    const int x0 = std::max(0, px - R), x1 = std::min(W - 1, px + R);
    const int y0 = std::max(0, py - R), y1 = std::min(H - 1, py + R);
    int qx = x0, qy = y0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (m[y * W + x] > m[qy * W + qx]) qx = x, qy = y;
    out->size_peaks[k] = refine(m, w, qx, qy);
  }
}

}  // namespace

void analyse_ncc_peak(const float* r, std::span<const float* const> per_size,
                      const cv::Rect& w, NccResult* out) {
  const int W = w.width, H = w.height, K = static_cast<int>(per_size.size());
  out->n_sizes = K;
  NccPeak all;
  analyse_sum(r, per_size, w, &all);
  out->peak = all.peak;
  out->subpixel = all.subpixel;
  out->score = all.score;
  out->size_scores = all.size_scores;
  out->prefix_peaks.fill(NccPeak{});
  if (K > 0) out->prefix_peaks[K - 1] = all;

  // Partial sums over the smaller sizes, accumulated in size order like the backends'
  // combined map.
  thread_local std::vector<float> partial;
  if (K > 1) partial.assign(per_size[0], per_size[0] + W * H);
  for (int j = 0; j + 1 < K; ++j) {
    if (j > 0)
      for (int i = 0; i < W * H; ++i) partial[i] += per_size[j][i];
    analyse_sum(partial.data(), per_size, w, &out->prefix_peaks[j]);
  }

  // Second peak: the best local maximum more than one pixel (Chebyshev) from the peak.
  const int px = all.peak.x - w.x, py = all.peak.y - w.y;
  const float peak = all.score;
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
