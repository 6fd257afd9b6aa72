// Image packing for the Vulkan kernels: one contiguous upload per run.
#include "kernels/vk/image_pack.h"

#include <algorithm>
#include <cstring>

namespace gazeflow::vk {

Status check_gray8(std::span<const cv::Mat> images) {
  for (size_t i = 0; i < images.size(); ++i)
    if (images[i].type() != CV_8UC1 || images[i].dims != 2)
      return Status::Error("image " + std::to_string(i) + ": expected CV_8UC1, got type " +
                           std::to_string(images[i].type()));
  return Status::Ok();
}

Status pack_images(std::span<const cv::Mat> images, const std::vector<bool>& used,
                   StagedBuffer* buffer, std::vector<uint32_t>* offsets, uint64_t* bytes) {
  offsets->assign(images.size(), 0);
  uint64_t total = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    if (!used[i]) continue;
    (*offsets)[i] = static_cast<uint32_t>(total);
    total += uint64_t(packed_pitch(images[i].cols)) * images[i].rows;
    if (total + kImagePadBytes > UINT32_MAX) return Status::Error("images of one run exceed 4 GiB");
  }
  total += kImagePadBytes;
  *bytes = total;
  Status s = buffer->reserve(total);
  if (!s.ok()) return s;
  auto* dst = static_cast<uint8_t*>(buffer->host());
  for (size_t i = 0; i < images.size(); ++i) {
    if (!used[i]) continue;
    const cv::Mat& m = images[i];
    const uint32_t pitch = packed_pitch(m.cols);
    uint8_t* out = dst + (*offsets)[i];
    if (m.isContinuous() && pitch == static_cast<uint32_t>(m.cols)) {
      std::memcpy(out, m.data, m.total());
    } else {
      for (int y = 0; y < m.rows; ++y) {
        std::memcpy(out + size_t(y) * pitch, m.ptr(y), m.cols);
        std::memset(out + size_t(y) * pitch + m.cols, 0, pitch - m.cols);
      }
    }
  }
  std::memset(dst + total - kImagePadBytes, 0, kImagePadBytes);
  return Status::Ok();
}

}  // namespace gazeflow::vk
