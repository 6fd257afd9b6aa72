// The Vulkan NccKernel: a device-resident texture atlas and one submission per batch: the
// maps (shaders/ncc_multisize.comp), then their peaks (shaders/ncc_peaks.comp), of which
// only the peak records come back unless a caller asks for the maps. Exposed for tests that
// inspect the atlas upload path and the bytes read back.
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "kernels/ncc.h"
#include "kernels/ncc_atlas.h"
#include "kernels/vk/buffer.h"
#include "kernels/vk/device.h"
#include "kernels/vk/pipeline.h"
#include "kernels/vk/sequence.h"

namespace gazeflow::vk {

class NccKernelVk final : public NccKernel {
 public:
  static Status create(std::shared_ptr<Device> device, std::unique_ptr<NccKernelVk>* out);
  const char* name() const override { return "ncc_vulkan"; }
  Status add_texture(const NccTexture& texture, int* id) override;
  Status update_texture(int id, const cv::Mat& patch) override;
  Status remove_texture(int id) override;
  Status run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
             std::span<NccResult> results, const NccRunOptions& options = {},
             NccMaps* maps = nullptr) override;

  // Debug accessors: runs that copied atlas data to the device, and the bytes copied.
  int atlas_uploads() const { return atlas_uploads_; }
  uint64_t atlas_bytes_uploaded() const { return atlas_bytes_uploaded_; }
  // Bytes the last run read back from the device (peak records, and maps when asked).
  uint64_t bytes_downloaded() const { return bytes_downloaded_; }
  // Largest patch side the shared-memory tiles of this device hold.
  int max_patch() const { return max_patch_; }

 private:
  // Where texture `id` lives in the device atlas, and its exact integer statistics.
  struct Slot {
    uint32_t offset = 0;    // first byte in the atlas
    uint32_t capacity = 0;  // bytes reserved there (word multiple)
    std::array<uint32_t, kMaxNccSizes> sum_t{};
    std::array<float, kMaxNccSizes> var_t{};
  };
  explicit NccKernelVk(std::shared_ptr<Device> device);
  // Gives texture `id` (already in atlas_) its atlas bytes, copies the patch there,
  // computes its per-size statistics and marks the bytes dirty.
  void place(int id);
  // Re-packs the live textures when removed ones waste more than half of the atlas.
  void compact();
  // Copies dirty atlas bytes into the device-side buffer and records their upload.
  Status sync_atlas();

  std::shared_ptr<Device> device_;
  std::unique_ptr<ComputePipeline> pipeline_, peaks_;
  std::unique_ptr<Sequence> sequence_;
  StagedBuffer images_, device_atlas_, jobs_, tiles_, maps_, records_;
  int max_patch_ = 0;

  NccAtlas atlas_;                   // validation and ids, shared with the CPU backend
  std::vector<Slot> slots_;          // index = id
  std::vector<uint8_t> atlas_host_;  // authoritative copy of the device atlas
  std::vector<std::pair<uint32_t, uint32_t>> dirty_;  // byte ranges [begin, end)
  bool atlas_all_dirty_ = false;
  int atlas_uploads_ = 0;
  uint64_t atlas_bytes_uploaded_ = 0;
  uint64_t bytes_downloaded_ = 0;
};

}  // namespace gazeflow::vk
