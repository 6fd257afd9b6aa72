// Packs the CV_8UC1 images of one run into a word buffer, four pixels per uint: each image
// starts on a word boundary and its rows on a multiple of 4 bytes (the row pitch), so that
// every row of an image has the same byte alignment; the buffer ends with kImagePadBytes of
// zeros, which the NCC shader's strips may read past the last pixel (and discard).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "kernels/vk/buffer.h"

namespace gazeflow::vk {

inline constexpr uint32_t kImagePadBytes = 64;

// Row pitch in the packed buffer: the width rounded up to a multiple of 4 bytes.
inline uint32_t packed_pitch(int cols) { return (static_cast<uint32_t>(cols) + 3u) & ~3u; }

// Images with used[i] false are skipped (offset 0). Fills offsets[i] (first byte of image
// i; its rows are packed_pitch(cols) apart) and *bytes (the bytes to upload, the padding
// included), growing `buffer` as needed.
Status pack_images(std::span<const cv::Mat> images, const std::vector<bool>& used,
                   StagedBuffer* buffer, std::vector<uint32_t>* offsets, uint64_t* bytes);

// The error for an image of the wrong type: "image 3: expected CV_8UC1, got ...".
Status check_gray8(std::span<const cv::Mat> images);

}  // namespace gazeflow::vk
