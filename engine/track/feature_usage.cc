// Per-feature pose use and the choice of the features that leave an over-full model.
#include "engine/track/feature_usage.h"

#include <algorithm>
#include <cstddef>
#include <limits>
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
  struct Candidate {
    int index;  // into model.features
    bool kept;  // not demoted
    int last;   // last use, at least its creation
    int frames;
    int id;
  };
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < model.features.size(); ++i) {
    const Feature& f = model.features[i];
    if (f.provenance.origin != FeatureOrigin::kExtension) continue;
    if (std::find(keep.begin(), keep.end(), f.id) != keep.end()) continue;
    candidates.push_back({static_cast<int>(i), !demoted(f.id),
                          std::max(last_used(f.id), f.provenance.frame), frames_used(f.id), f.id});
  }
  // One at a time, so that a removal changes its neighbours' spacing: the candidate with the
  // smallest key (not demoted, distance to its nearest remaining feature, last use, frames,
  // id) leaves. The two of a close pair share the distance, so the less used of them goes.
  std::vector<char> present(model.features.size(), 1);
  std::vector<int> out;
  while (static_cast<int>(out.size()) < excess && !candidates.empty()) {
    size_t worst = 0;
    std::tuple<bool, double, int, int, int> worst_key;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const Candidate& k = candidates[c];
      const cv::Vec3d& p = model.features[k.index].position;
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t j = 0; j < model.features.size(); ++j)
        if (present[j] && static_cast<int>(j) != k.index)
          nearest = std::min(nearest, cv::norm(model.features[j].position - p));
      const auto key = std::make_tuple(k.kept, nearest, k.last, k.frames, k.id);
      if (c == 0 || key < worst_key) {
        worst = c;
        worst_key = key;
      }
    }
    present[candidates[worst].index] = 0;
    out.push_back(candidates[worst].id);
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(worst));
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace gazeflow
