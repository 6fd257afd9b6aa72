// Per-feature pose use and the choice of the features that leave an over-full model.
#include "engine/track/feature_usage.h"

#include <algorithm>
#include <tuple>

namespace gazeflow {

void FeatureUsage::reset() { by_id_.clear(); }

void FeatureUsage::record(int frame, const TrackedFeatures& used, const StereoPoseResult& pose) {
  const bool cams[2] = {pose.used_right, pose.used_left};
  const std::vector<char>* masks[2] = {&pose.right.inlier_mask, &pose.left.inlier_mask};
  for (int c = 0; c < 2; ++c) {
    if (!cams[c]) continue;
    const std::vector<int>& ids = used.feature_ids[c];
    for (size_t i = 0; i < ids.size() && i < masks[c]->size(); ++i) {
      if (!(*masks[c])[i] || ids[i] < 0) continue;
      if (ids[i] >= static_cast<int>(by_id_.size())) by_id_.resize(ids[i] + 1);
      Use& u = by_id_[ids[i]];
      if (u.last == frame) continue;  // seen in the other camera already
      u.last = frame;
      ++u.frames;
    }
  }
}

void FeatureUsage::forget(int feature_id) {
  if (feature_id >= 0 && feature_id < static_cast<int>(by_id_.size())) by_id_[feature_id] = Use{};
}

int FeatureUsage::last_used(int id) const {
  return id >= 0 && id < static_cast<int>(by_id_.size()) ? by_id_[id].last : -1;
}

int FeatureUsage::frames_used(int id) const {
  return id >= 0 && id < static_cast<int>(by_id_.size()) ? by_id_[id].frames : 0;
}

std::vector<int> FeatureUsage::over_budget(const FaceModel& model, int max_features,
                                           const std::function<bool(int)>& demoted,
                                           std::span<const int> keep) const {
  const int excess = static_cast<int>(model.features.size()) - max_features;
  if (excess <= 0) return {};
  // (not demoted, last use, frames used, id): the smallest leave first.
  std::vector<std::tuple<bool, int, int, int>> candidates;
  for (const Feature& f : model.features) {
    if (f.provenance.origin != FeatureOrigin::kExtension) continue;
    if (std::find(keep.begin(), keep.end(), f.id) != keep.end()) continue;
    const int last = std::max(last_used(f.id), f.provenance.frame);
    candidates.emplace_back(!demoted(f.id), last, frames_used(f.id), f.id);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<int> out;
  for (size_t i = 0; i < candidates.size() && static_cast<int>(out.size()) < excess; ++i)
    out.push_back(std::get<3>(candidates[i]));
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace gazeflow
