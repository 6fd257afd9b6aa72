// Texture validation and the per-size template statistics of eq. 4.7.
#include "kernels/ncc_atlas.h"

#include <string>

namespace gazeflow {

Status NccAtlas::fill(const cv::Mat& patch, const std::vector<int>& sizes, NccAtlasEntry* e) {
  if (sizes.empty() || static_cast<int>(sizes.size()) > kMaxNccSizes)
    return Status::Error("NCC texture needs 1.." + std::to_string(kMaxNccSizes) + " sizes");
  for (size_t k = 0; k < sizes.size(); ++k) {
    if (sizes[k] < 1 || sizes[k] % 2 == 0)
      return Status::Error("NCC texture size " + std::to_string(sizes[k]) + " must be odd");
    if (k > 0 && sizes[k] <= sizes[k - 1])
      return Status::Error("NCC texture sizes must be ascending");
  }
  const int side = sizes.back();
  if (patch.type() != CV_8UC1 || patch.rows != side || patch.cols != side)
    return Status::Error("NCC texture patch must be CV_8UC1 " + std::to_string(side) + "x" +
                         std::to_string(side));
  e->used = true;
  e->side = side;
  e->sizes = sizes;
  e->patch = patch.clone();
  e->centre_mean = cv::mean(patch)[0];
  e->shifted.resize(static_cast<size_t>(side) * side);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x)
      e->shifted[y * side + x] = static_cast<float>(patch.at<uint8_t>(y, x) - e->centre_mean);
  const int c = side / 2;
  for (size_t k = 0; k < sizes.size(); ++k) {
    const int h = sizes[k] / 2, n = sizes[k] * sizes[k];
    double s = 0, ss = 0, bs = 0;
    for (int y = c - h; y <= c + h; ++y)
      for (int x = c - h; x <= c + h; ++x) {
        const double t = patch.at<uint8_t>(y, x);
        s += t;
        ss += t * t;
        bs += e->shifted[y * side + x];
      }
    e->mean[k] = s / n;
    // Integer sums are exact in double, so a flat square gives exactly 0.
    e->var_sum[k] = (n * ss - s * s) / n;
    e->b_sum[k] = bs;
  }
  return Status::Ok();
}

Status NccAtlas::add(const NccTexture& texture, int* id) {
  NccAtlasEntry e;
  if (Status s = fill(texture.patch, texture.sizes, &e); !s.ok()) return s;
  int slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
    entries_[slot] = std::move(e);
  } else {
    slot = static_cast<int>(entries_.size());
    entries_.push_back(std::move(e));
  }
  ++version_;
  *id = slot;
  return Status::Ok();
}

Status NccAtlas::update(int id, const cv::Mat& patch) {
  if (!find(id)) return Status::Error("NCC texture " + std::to_string(id) + " does not exist");
  NccAtlasEntry e;
  if (Status s = fill(patch, entries_[id].sizes, &e); !s.ok()) return s;
  entries_[id] = std::move(e);
  ++version_;
  return Status::Ok();
}

Status NccAtlas::remove(int id) {
  if (!find(id)) return Status::Error("NCC texture " + std::to_string(id) + " does not exist");
  entries_[id] = NccAtlasEntry{};
  free_.push_back(id);
  ++version_;
  return Status::Ok();
}

const NccAtlasEntry* NccAtlas::find(int id) const {
  if (id < 0 || id >= static_cast<int>(entries_.size()) || !entries_[id].used) return nullptr;
  return &entries_[id];
}

}  // namespace gazeflow
