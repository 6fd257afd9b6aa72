// Host-side texture atlas shared by the NCC backends: validated textures plus the
// per-size constants of eq. 4.7 (means, variances) computed once per texture change.
#pragma once
#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "kernels/ncc.h"

namespace gazeflow {

struct NccAtlasEntry {
  bool used = false;
  int side = 0;                // sizes.back()
  std::vector<int> sizes;
  cv::Mat patch;               // CV_8UC1 side x side (owned copy)
  double centre_mean = 0;      // c: mean of the whole patch
  std::vector<float> shifted;  // b = T - c, row-major side x side
  std::array<double, kMaxNccSizes> mean{};     // mean of T over square k
  std::array<double, kMaxNccSizes> var_sum{};  // sum over square k of (T - mean_k)^2
  std::array<double, kMaxNccSizes> b_sum{};    // sum over square k of b (as stored)
};

class NccAtlas {
 public:
  Status add(const NccTexture& texture, int* id);
  Status update(int id, const cv::Mat& patch);
  Status remove(int id);
  const NccAtlasEntry* find(int id) const;
  const std::vector<NccAtlasEntry>& entries() const { return entries_; }
  // Bumped on every change, so a device copy knows when to re-upload.
  uint64_t version() const { return version_; }

 private:
  static Status fill(const cv::Mat& patch, const std::vector<int>& sizes, NccAtlasEntry* e);
  std::vector<NccAtlasEntry> entries_;
  std::vector<int> free_;
  uint64_t version_ = 0;
};

}  // namespace gazeflow
