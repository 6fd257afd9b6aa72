// Packs the CV_8UC1 images of one run into a word buffer, four pixels per uint, each image
// starting on a word boundary (the shaders read them with GF_BYTE).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "kernels/vk/buffer.h"

namespace gazeflow::vk {

// Images with used[i] false are skipped (offset 0). Fills offsets[i] (first byte of image
// i) and *bytes (the bytes to upload), growing `buffer` as needed.
Status pack_images(std::span<const cv::Mat> images, const std::vector<bool>& used,
                   StagedBuffer* buffer, std::vector<uint32_t>* offsets, uint64_t* bytes);

// The error for an image of the wrong type: "image 3: expected CV_8UC1, got ...".
Status check_gray8(std::span<const cv::Mat> images);

}  // namespace gazeflow::vk
