// The Vulkan NccKernel: a device-resident texture atlas and one submission per batch: the
// maps (shaders/ncc_multisize.comp), then their peaks (shaders/ncc_peaks.comp), of which
// only the peak records come back unless a caller asks for the maps. Up to kInFlight batches
// run at once, each in a slot with buffers of its own (submit/collect). Exposed for tests
// that inspect the atlas upload path and the bytes read back.
#pragma once
#include <array>
#include <atomic>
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
  int max_in_flight() const override { return kInFlight; }
  Status submit(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                std::span<NccResult> results, const NccRunOptions& options, NccMaps* maps,
                NccTicket* ticket) override;
  Status collect(NccTicket* ticket) override;

  // Batches in flight at most: one being packed, one on the device, one being collected.
  static constexpr int kInFlight = 3;

  // Debug accessors: runs that copied atlas data to the device, and the bytes copied.
  int atlas_uploads() const { return atlas_uploads_; }
  uint64_t atlas_bytes_uploaded() const { return atlas_bytes_uploaded_; }
  // Bytes the last submitted batch reads back (peak records, and maps when asked).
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
  // Mirrors `struct Job` of ncc_multisize.comp (std430: 6 x 16 bytes).
  struct GpuJob {
    uint32_t image[4];  // first byte, row pitch, height, first texture byte
    uint32_t shape[4];  // S, K, first output float, unused
    int32_t window[4];  // x, y, w, h
    uint32_t sizes[4];
    uint32_t sum_t[4];
    float var_t[4];
  };
  static_assert(sizeof(GpuJob) == 96);
  // One in-flight slot: its own copy of the atlas, staging, descriptor sets and command
  // buffer, and what collect() needs to turn its peak records into results.
  struct Batch {
    explicit Batch(const std::shared_ptr<Device>& device);
    StagedBuffer images, atlas, jobs, tiles, maps, records;
    std::vector<std::pair<uint32_t, uint32_t>> stale;  // atlas bytes this copy lacks
    bool atlas_all_stale = true;
    std::atomic<bool> busy{false};  // submitted and not collected
    std::vector<GpuJob> gpu;
    std::vector<int> gpu_of;  // job -> index in gpu, -1 when clipped away
    std::span<NccResult> out_results;  // the caller's, filled by collect()
    NccMaps* out_maps = nullptr;
    NccRunOptions options;
    bool want_maps = false;
    // Last: destroyed first, waiting for the device before the buffers above go.
    std::unique_ptr<Sequence> sequence;
  };
  explicit NccKernelVk(std::shared_ptr<Device> device);
  // Gives texture `id` (already in atlas_) its atlas bytes, copies the patch there,
  // computes its per-size statistics and marks the bytes stale in every slot.
  void place(int id);
  // Re-packs the live textures when removed ones waste more than half of the atlas.
  void compact();
  // Brings the slot's atlas copy up to date: stale bytes copied from atlas_host_ and their
  // device copies recorded. Returns the bytes recorded in *bytes.
  Status sync_atlas(Batch& b, VkCommandBuffer cmd, uint64_t* bytes);

  std::shared_ptr<Device> device_;
  std::unique_ptr<ComputePipeline> pipeline_, wide_pipeline_, peaks_;  // narrow, wide strips
  int max_patch_ = 0;

  NccAtlas atlas_;                   // validation and ids, shared with the CPU backend
  std::vector<Slot> slots_;          // index = id
  std::vector<uint8_t> atlas_host_;  // authoritative copy of the slots' atlases
  std::vector<std::unique_ptr<Batch>> batches_;  // kInFlight slots (after the pipelines:
                                                 // destroyed before their descriptor sets)
  int atlas_uploads_ = 0;
  uint64_t atlas_bytes_uploaded_ = 0;
  uint64_t bytes_downloaded_ = 0;
};

}  // namespace gazeflow::vk
