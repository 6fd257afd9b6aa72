// Vulkan multisize ZNCC (thesis §4.1.2, eq. 4.7-4.9): the whole batch of jobs is scored by
// one dispatch and its peaks found by a second (eq. 4.8), in one submission; collect() fits
// the sub-pixel parabolas from the values the peak records carry (kernels/vk/peak_record.h).
// Each in-flight slot has its own atlas copy, brought up to date from atlas_host_ when the
// slot is next used, so a texture update never touches bytes a running batch reads.
#include "kernels/vk/ncc_vk.h"

#include <algorithm>
#include <cstring>

#include "kernels/ncc_peak.h"
#include "kernels/vk/image_pack.h"
#include "kernels/vk/peak_record.h"

namespace gazeflow::vk {
namespace {

// Invocations per workgroup and adjacent candidates per invocation (spec constants 0-1 of
// ncc_multisize.comp). A tile is one job's rows [y0, y0 + kGroup / gx) of strips; gx strips
// of `strip` candidates cover the window's width. Two variants of the shader: strips of 16
// for batches of narrow windows (tracking, 33 wide: 3 strips x 21 rows) and of 32 for wide
// ones (stereo bands, 256 wide: 8 strips x 8 rows). Measured on lavapipe, one run: tracking
// 815 ms with 16 against 885 with 32, stereo 1580 ms with 16 against 1100 with 32; strips of
// 8 took 1015 / 2440 ms and of 4 1480 / 4260 (docs/backends.md).
constexpr uint32_t kGroup = 64, kNarrowStrip = 16, kWideStrip = 32;
// A batch whose windows average at least this width runs the wide variant.
constexpr uint64_t kWideWindow = 64;
// Invocations of a peak workgroup (one per job; spec constant 0 of ncc_peaks.comp).
constexpr uint32_t kPeakGroup = 64;
// Integer sums stay exact up to this patch side (255^2 * 255^2 < 2^32).
constexpr uint32_t kPatchCap = 255;

uint32_t words(uint32_t bytes) { return (bytes + 3u) & ~3u; }

}  // namespace

NccKernelVk::Batch::Batch(const std::shared_ptr<Device>& device)
    : images(device, StagedBuffer::Direction::kUpload),
      atlas(device, StagedBuffer::Direction::kUpload),
      jobs(device, StagedBuffer::Direction::kUpload),
      tiles(device, StagedBuffer::Direction::kUpload),
      maps(device, StagedBuffer::Direction::kDownload),
      records(device, StagedBuffer::Direction::kDownload) {}

NccKernelVk::NccKernelVk(std::shared_ptr<Device> device) : device_(std::move(device)) {}

Status NccKernelVk::create(std::shared_ptr<Device> device, std::unique_ptr<NccKernelVk>* out) {
  auto k = std::unique_ptr<NccKernelVk>(new NccKernelVk(device));
  // No shared memory: the patch side is bounded only by exact integer sums.
  k->max_patch_ = static_cast<int>(kPatchCap);
  const uint32_t narrow[] = {kGroup, kNarrowStrip}, wide[] = {kGroup, kWideStrip};
  Status s = ComputePipeline::create(device, "ncc_multisize", 5, sizeof(uint32_t), narrow,
                                     &k->pipeline_, kInFlight);
  if (s.ok())
    s = ComputePipeline::create(device, "ncc_multisize", 5, sizeof(uint32_t), wide,
                                &k->wide_pipeline_, kInFlight);
  if (!s.ok()) return s;
  const uint32_t peak_spec[] = {kPeakGroup, static_cast<uint32_t>(kNccSizePeakRadius)};
  s = ComputePipeline::create(device, "ncc_peaks", 3, sizeof(uint32_t), peak_spec, &k->peaks_,
                              kInFlight);
  if (!s.ok()) return s;
  for (int i = 0; i < kInFlight; ++i) {
    auto b = std::make_unique<Batch>(device);
    s = Sequence::create(device, &b->sequence);
    if (!s.ok()) return s;
    k->batches_.push_back(std::move(b));
  }
  *out = std::move(k);
  return Status::Ok();
}

void NccKernelVk::place(int id) {
  const NccAtlasEntry& e = *atlas_.find(id);
  const int S = e.side;
  const uint32_t need = words(static_cast<uint32_t>(S * S));
  if (static_cast<int>(slots_.size()) <= id) slots_.resize(id + 1);
  Slot& t = slots_[id];
  if (t.capacity < need) {  // new id, or a reused id with a larger patch: append
    t.offset = static_cast<uint32_t>(atlas_host_.size());
    t.capacity = need;
    atlas_host_.resize(atlas_host_.size() + need, 0);
  }
  uint8_t* dst = atlas_host_.data() + t.offset;
  for (int y = 0; y < S; ++y) std::memcpy(dst + size_t(y) * S, e.patch.ptr(y), S);
  // Template statistics per concentric size, exact in 64-bit integers: sum T and
  // n sum T^2 - (sum T)^2 (the zero-mean template trick: the shader never needs T - mean).
  t.sum_t.fill(0);
  t.var_t.fill(0);
  for (size_t k = 0; k < e.sizes.size(); ++k) {
    const int s = e.sizes[k], o = (S - s) / 2;
    int64_t sum = 0, sum2 = 0;
    for (int y = o; y < o + s; ++y)
      for (int x = o; x < o + s; ++x) {
        const int64_t v = dst[size_t(y) * S + x];
        sum += v;
        sum2 += v * v;
      }
    const int64_t n = int64_t(s) * s;
    t.sum_t[k] = static_cast<uint32_t>(sum);
    t.var_t[k] = static_cast<float>(n * sum2 - sum * sum);
  }
  for (auto& b : batches_) {
    if (b->atlas_all_stale) continue;
    // A slot left unused for long would collect ranges without end: past a bound, it
    // takes the whole atlas when next used.
    if (b->stale.size() >= 4096) {
      b->stale.clear();
      b->atlas_all_stale = true;
    } else {
      b->stale.emplace_back(t.offset, t.offset + t.capacity);
    }
  }
}

void NccKernelVk::compact() {
  uint64_t live = 0;
  for (size_t id = 0; id < slots_.size(); ++id)
    if (atlas_.find(static_cast<int>(id))) live += slots_[id].capacity;
  if (atlas_host_.size() <= 4096 || 2 * live >= atlas_host_.size()) return;
  atlas_host_.clear();
  for (size_t id = 0; id < slots_.size(); ++id) {
    slots_[id] = Slot{};
    if (atlas_.find(static_cast<int>(id))) place(static_cast<int>(id));
  }
  // Batches in flight keep their own copies; the others take the new layout whole.
  for (auto& b : batches_) {
    b->stale.clear();
    b->atlas_all_stale = true;
  }
}

Status NccKernelVk::add_texture(const NccTexture& texture, int* id) {
  if (!texture.sizes.empty() && texture.sizes.back() > max_patch_)
    return Status::Error("NCC texture size " + std::to_string(texture.sizes.back()) +
                         " exceeds the Vulkan limit " + std::to_string(max_patch_) + " on " +
                         device_->info().name);
  Status s = atlas_.add(texture, id);
  if (!s.ok()) return s;
  place(*id);
  return Status::Ok();
}

Status NccKernelVk::update_texture(int id, const cv::Mat& patch) {
  Status s = atlas_.update(id, patch);
  if (!s.ok()) return s;
  place(id);
  return Status::Ok();
}

Status NccKernelVk::remove_texture(int id) {
  // The atlas bytes stay reserved for the id, which NccAtlas hands out again first.
  return atlas_.remove(id);
}

Status NccKernelVk::sync_atlas(Batch& b, VkCommandBuffer cmd, uint64_t* bytes) {
  *bytes = 0;
  bool reallocated = false;
  Status s = b.atlas.reserve(std::max<size_t>(atlas_host_.size(), 4), &reallocated);
  if (!s.ok()) return s;
  if (reallocated || b.atlas_all_stale) b.stale.assign(1, {0u, static_cast<uint32_t>(atlas_host_.size())});
  auto* dst = static_cast<uint8_t*>(b.atlas.host());
  for (const auto& [begin, end] : b.stale) {
    if (end <= begin) continue;
    std::memcpy(dst + begin, atlas_host_.data() + begin, end - begin);
    b.atlas.record_upload(cmd, begin, end - begin);
    *bytes += end - begin;
  }
  b.stale.clear();
  b.atlas_all_stale = false;
  return Status::Ok();
}

Status NccKernelVk::run(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                        std::span<NccResult> results, const NccRunOptions& options,
                        NccMaps* maps) {
  NccTicket ticket;
  Status s = submit(images, jobs, results, options, maps, &ticket);
  if (!s.ok()) return s;
  return collect(&ticket);
}

Status NccKernelVk::submit(std::span<const cv::Mat> images, std::span<const NccJob> jobs,
                           std::span<NccResult> results, const NccRunOptions& options,
                           NccMaps* maps, NccTicket* ticket) {
  ticket->slot = -1;
  if (results.size() < jobs.size())
    return Status::Error("NCC run: " + std::to_string(results.size()) + " results for " +
                         std::to_string(jobs.size()) + " jobs");
  if (maps) {
    maps->combined.assign(jobs.size(), cv::Mat());
    maps->per_size.assign(jobs.size(), {});
  }
  if (jobs.empty()) return Status::Ok();
  Status s = check_gray8(images);
  if (!s.ok()) return s;

  // Validate, clip (same rule as the CPU backend) and lay out the outputs.
  for (size_t i = 0; i < jobs.size(); ++i) {
    const NccJob& job = jobs[i];
    const std::string where = "NCC job " + std::to_string(i);
    if (job.image < 0 || job.image >= static_cast<int>(images.size()))
      return Status::Error(where + ": no image " + std::to_string(job.image));
    const NccAtlasEntry* e = atlas_.find(job.texture);
    if (!e) return Status::Error(where + ": no texture " + std::to_string(job.texture));
    const cv::Mat& img = images[job.image];
    if (e->side > img.cols || e->side > img.rows)
      return Status::Error(where + ": texture " + std::to_string(job.texture) + " (" +
                           std::to_string(e->side) + "x" + std::to_string(e->side) +
                           ") is larger than image " + std::to_string(job.image) + " (" +
                           std::to_string(img.cols) + "x" + std::to_string(img.rows) + ")");
  }
  // The lowest free slot, so that a caller with one batch at a time always uses slot 0
  // (and uploads each texture change once).
  int slot = -1;
  for (int i = 0; i < kInFlight && slot < 0; ++i)
    if (!batches_[i]->busy.load(std::memory_order_acquire)) slot = i;
  if (slot < 0)
    return Status::Error("NCC submit: " + std::to_string(kInFlight) +
                         " batches already in flight (collect one first)");
  Batch& b = *batches_[slot];
  compact();
  std::vector<GpuJob>& gpu = b.gpu;
  gpu.clear();
  b.gpu_of.assign(jobs.size(), -1);
  std::vector<std::array<uint32_t, 4>> tiles;
  std::vector<bool> used(images.size(), false);
  uint64_t out_floats = 0;
  // Windows clipped (same rule as the CPU backend) once; the variant from their mean width.
  std::vector<cv::Rect> clipped(jobs.size());
  uint64_t width_sum = 0, n_windows = 0;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const NccAtlasEntry& e = *atlas_.find(jobs[i].texture);
    clipped[i] = clip_ncc_window(jobs[i].window, images[jobs[i].image].size(), e.side / 2);
    if (clipped[i].empty()) continue;
    width_sum += static_cast<uint64_t>(clipped[i].width);
    ++n_windows;
  }
  const bool wide = n_windows > 0 && width_sum >= kWideWindow * n_windows;
  const uint32_t strip = wide ? kWideStrip : kNarrowStrip;
  ComputePipeline& scorer = wide ? *wide_pipeline_ : *pipeline_;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const NccJob& job = jobs[i];
    const NccAtlasEntry& e = *atlas_.find(job.texture);
    const Slot& t = slots_[job.texture];
    const cv::Mat& img = images[job.image];
    const int K = static_cast<int>(e.sizes.size());
    NccResult& r = results[i];
    r = NccResult{};
    r.window = clipped[i];
    r.n_sizes = K;
    if (r.window.empty()) continue;

    GpuJob g{};
    g.image[1] = packed_pitch(img.cols);
    g.image[2] = static_cast<uint32_t>(img.rows);
    g.image[3] = t.offset;
    g.shape[0] = static_cast<uint32_t>(e.side);
    g.shape[1] = static_cast<uint32_t>(K);
    g.shape[2] = static_cast<uint32_t>(out_floats);
    g.window[0] = r.window.x;
    g.window[1] = r.window.y;
    g.window[2] = r.window.width;
    g.window[3] = r.window.height;
    for (int k = 0; k < K; ++k) {
      g.sizes[k] = static_cast<uint32_t>(e.sizes[k]);
      g.sum_t[k] = t.sum_t[k];
      g.var_t[k] = t.var_t[k];
    }
    const uint32_t index = static_cast<uint32_t>(gpu.size());
    const uint32_t gx = std::min<uint32_t>((r.window.width + strip - 1) / strip, kGroup);
    const uint32_t rows = kGroup / gx;
    for (uint32_t y = 0; y < uint32_t(r.window.height); y += rows)
      for (uint32_t x = 0; x < uint32_t(r.window.width); x += gx * strip)
        tiles.push_back({index, x, y, gx});
    out_floats += uint64_t(1 + K) * r.window.area();
    used[job.image] = true;
    b.gpu_of[i] = static_cast<int>(index);
    gpu.push_back(g);
  }
  if (gpu.empty()) return Status::Ok();  // nothing to score: no dispatch
  const uint64_t max_range = device_->limits().maxStorageBufferRange;
  if (out_floats * 4 > max_range)
    return Status::Error("ncc run: maps of " + std::to_string(out_floats * 4) +
                         " bytes exceed the device's storage buffer range");

  // Host side of every buffer of the slot.
  std::vector<uint32_t> offsets;
  uint64_t image_bytes = 0;
  s = pack_images(images, used, &b.images, &offsets, &image_bytes);
  if (!s.ok()) return s;
  if (image_bytes > max_range) return Status::Error("ncc run: images exceed the device's storage buffer range");
  for (size_t i = 0; i < jobs.size(); ++i)
    if (b.gpu_of[i] >= 0) gpu[b.gpu_of[i]].image[0] = offsets[jobs[i].image];
  const uint64_t job_bytes = gpu.size() * sizeof(GpuJob);
  const uint64_t tile_bytes = tiles.size() * sizeof(tiles[0]);
  s = b.jobs.reserve(job_bytes);
  if (s.ok()) s = b.tiles.reserve(tile_bytes);
  if (s.ok()) s = b.maps.reserve(out_floats * 4);
  const uint64_t record_bytes = gpu.size() * sizeof(PeakRecord);
  if (s.ok()) s = b.records.reserve(record_bytes);
  if (!s.ok()) return s;
  std::memcpy(b.jobs.host(), gpu.data(), job_bytes);
  std::memcpy(b.tiles.host(), tiles.data(), tile_bytes);
  b.want_maps = maps && (options.want_maps || options.want_size_maps);

  // One command buffer: uploads, the two dispatches, download. The slot's descriptor
  // sets are free (its last batch was collected); buffers may have been reallocated by
  // reserve(), and rebinding is cheap, so always rebind.
  s = b.sequence->begin();
  if (!s.ok()) return s;
  VkCommandBuffer cmd = b.sequence->cmd();
  uint64_t atlas_bytes = 0;
  s = sync_atlas(b, cmd, &atlas_bytes);
  if (!s.ok()) return s;
  const BufferRange ranges[] = {{b.images.device_buffer(), b.images.capacity()},
                                {b.atlas.device_buffer(), b.atlas.capacity()},
                                {b.jobs.device_buffer(), b.jobs.capacity()},
                                {b.tiles.device_buffer(), b.tiles.capacity()},
                                {b.maps.device_buffer(), b.maps.capacity()}};
  scorer.bind(ranges, static_cast<uint32_t>(slot));
  const BufferRange peak_ranges[] = {{b.jobs.device_buffer(), b.jobs.capacity()},
                                     {b.maps.device_buffer(), b.maps.capacity()},
                                     {b.records.device_buffer(), b.records.capacity()}};
  peaks_->bind(peak_ranges, static_cast<uint32_t>(slot));
  b.images.record_upload(cmd, 0, image_bytes);
  b.jobs.record_upload(cmd, 0, job_bytes);
  b.tiles.record_upload(cmd, 0, tile_bytes);
  if (!b.images.unified())
    b.sequence->barrier(VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  const uint32_t n_tiles = static_cast<uint32_t>(tiles.size());
  scorer.record(cmd, &n_tiles, n_tiles, static_cast<uint32_t>(slot));
  b.sequence->barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  const uint32_t n_jobs = static_cast<uint32_t>(gpu.size());
  peaks_->record(cmd, &n_jobs, n_jobs, static_cast<uint32_t>(slot));
  // Only the records come back, and the maps when a caller asked for them.
  const bool staged = !b.records.unified() || (b.want_maps && !b.maps.unified());
  if (staged) {
    b.sequence->barrier(VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                        VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    if (!b.records.unified()) b.records.record_download(cmd, record_bytes);
    if (b.want_maps && !b.maps.unified()) b.maps.record_download(cmd, out_floats * 4);
  }
  // What the host reads was written by the peak shader (unified memory) or by the copies.
  b.sequence->barrier(VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                      VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
  s = b.sequence->submit();
  if (!s.ok()) {
    // The slot's atlas copy may be half written: it takes the whole atlas next time.
    b.atlas_all_stale = true;
    return s;
  }
  if (atlas_bytes > 0) {
    ++atlas_uploads_;
    atlas_bytes_uploaded_ += atlas_bytes;
  }
  bytes_downloaded_ = record_bytes + (b.want_maps ? out_floats * 4 : 0);
  b.out_results = results;
  b.out_maps = maps;
  b.options = options;
  b.busy.store(true, std::memory_order_release);
  ticket->slot = slot;
  return Status::Ok();
}

Status NccKernelVk::collect(NccTicket* ticket) {
  const int slot = ticket->slot;
  ticket->slot = -1;
  if (slot < 0) return Status::Ok();  // nothing was dispatched
  if (slot >= kInFlight || !batches_[slot]->busy.load(std::memory_order_acquire))
    return Status::Error("NCC collect: slot " + std::to_string(slot) + " holds no batch");
  Batch& b = *batches_[slot];
  Status s = b.sequence->wait();
  if (s.ok()) {
    // The device's peaks, fitted on the host (peak_record.h).
    const auto* records = static_cast<const PeakRecord*>(b.records.host());
    const float* out = static_cast<const float*>(b.maps.host());
    for (size_t i = 0; i < b.gpu_of.size(); ++i) {
      if (b.gpu_of[i] < 0) continue;
      const GpuJob& g = b.gpu[b.gpu_of[i]];
      NccResult& r = b.out_results[i];
      const int K = static_cast<int>(g.shape[1]);
      result_from_record(records[b.gpu_of[i]], r.window, K, &r);
      r.valid = true;
      if (!b.want_maps) continue;
      const size_t plane = size_t(r.window.area());
      const float* combined = out + g.shape[2];
      const cv::Size shape = r.window.size();
      if (b.options.want_maps)
        b.out_maps->combined[i] = cv::Mat(shape, CV_32F, const_cast<float*>(combined)).clone();
      if (b.options.want_size_maps)
        for (int k = 0; k < K; ++k)
          b.out_maps->per_size[i].push_back(
              cv::Mat(shape, CV_32F, const_cast<float*>(combined + (k + 1) * plane)).clone());
    }
  }
  b.out_results = {};
  b.out_maps = nullptr;
  b.busy.store(false, std::memory_order_release);
  return s;
}

}  // namespace gazeflow::vk
