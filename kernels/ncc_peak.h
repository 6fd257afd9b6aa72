// Shared by every NCC backend: clipping of a job's window, and the peak analysis of its
// maps (argmax eq. 4.8, parabolic sub-pixel fit, per-size scores and peaks, peak ratio).
#pragma once
#include <span>

#include <opencv2/core.hpp>

#include "kernels/ncc.h"

namespace gazeflow {

// Candidate centres whose largest patch (half side `half`) lies inside the image.
cv::Rect clip_ncc_window(const cv::Rect& window, const cv::Size& image, int half);

// Vertex offset of the parabola through (-1, a), (0, b), (1, c), clamped to [-0.5, 0.5]; 0
// when b is not a strict maximum. The sub-pixel fit of every backend.
float ncc_parabola_offset(float a, float b, float c);

// Fills `out` (peak, subpixel, score, size_scores, peak_ratio, prefix_peaks) from the maps
// of one job. `combined` is window.height x window.width row-major; `per_size[k]` likewise.
// Ties in every argmax go to the first candidate in row-major order.
void analyse_ncc_peak(const float* combined, std::span<const float* const> per_size,
                      const cv::Rect& window, NccResult* out);

}  // namespace gazeflow
