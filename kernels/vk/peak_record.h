// What shaders/ncc_peaks.comp returns per job — integer argmaxes and the map values around
// them — and its conversion into an NccResult with the CPU backend's sub-pixel fit, so that
// the Vulkan results equal the host's analysis of the same maps.
#pragma once
#include <cstdint>

#include <opencv2/core.hpp>

#include "kernels/ncc.h"

namespace gazeflow::vk {

// Mirrors `struct Record` of ncc_peaks.comp (std430, 4-byte members only).
struct PeakFit {
  uint32_t index;  // row-major in the clipped window
  float v[5];      // the map there, left, right, above, below
};
struct PeakPrefix {
  PeakFit sum;  // argmax of the sum over the j + 1 smallest sizes
  float size_scores[kMaxNccSizes];
  PeakFit size_peaks[kMaxNccSizes];
};
struct PeakRecord {
  PeakPrefix prefix[kMaxNccSizes];
  float second;  // best other local maximum of the full sum; -inf when none
  uint32_t pad[3];
};
static_assert(kMaxNccSizes == 4 && sizeof(PeakRecord) == 560, "must match ncc_peaks.comp");

// Fills `out` (as analyse_ncc_peak does from the maps) from a job's record; `window` is the
// clipped window, `n_sizes` its texture's sizes.
void result_from_record(const PeakRecord& record, const cv::Rect& window, int n_sizes,
                        NccResult* out);

}  // namespace gazeflow::vk
