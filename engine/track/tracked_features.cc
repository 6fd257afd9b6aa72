// Best texture per feature and camera, threshold on every size, correspondences per camera.
#include "engine/track/tracked_features.h"

#include <algorithm>

#include "engine/pose/camera_points.h"

namespace gazeflow {

TrackedFeatures collect_tracked_features(const StereoRig& rig, const FaceModel& model,
                                         std::span<const TrackSlot> slots,
                                         std::span<const NccResult> results, float threshold) {
  TrackedFeatures out;
  const int n_ids = model.features.empty() ? 0 : model.features.back().id + 1;
  std::vector<const NccResult*> best(2 * n_ids, nullptr);
  std::vector<int> best_texture(2 * n_ids, -1);
  for (size_t i = 0; i < slots.size() && i < results.size(); ++i) {
    const NccResult& r = results[i];
    const int id = slots[i].feature_id;
    if (!r.valid || id < 0 || id >= n_ids) continue;
    const int key = 2 * id + static_cast<int>(slots[i].camera);
    if (!best[key] || r.score > best[key]->score) {
      best[key] = &r;
      best_texture[key] = slots[i].texture_index;
    }
  }
  std::vector<char> tracked(n_ids, 0);
  for (const Feature& f : model.features) {
    for (int c = 0; c < 2; ++c) {
      const NccResult* b = best[2 * f.id + c];
      if (!b) continue;
      bool ok = true;
      for (int k = 0; k < b->n_sizes; ++k) ok &= b->size_scores[k] > threshold;  // eq. 4.9
      if (!ok) continue;
      out.camera[c].model_points.emplace_back(f.position[0], f.position[1], f.position[2]);
      out.feature_ids[c].push_back(f.id);
      out.pixels[c].emplace_back(b->subpixel.x, b->subpixel.y);
      out.scores[c].push_back(b->score);
      out.textures[c].push_back(best_texture[2 * f.id + c]);
      tracked[f.id] = 1;
    }
  }
  for (int c = 0; c < 2; ++c) {
    const CameraIntrinsics& K = intrinsics(rig, static_cast<Camera>(c));
    out.camera[c].focal_px = focal_px(K);
    out.camera[c].normalized_points = normalize_points(out.pixels[c], K);
  }
  out.n_features = static_cast<int>(std::count(tracked.begin(), tracked.end(), 1));
  return out;
}

TrackedFeatures select_tracked_features(const TrackedFeatures& t,
                                        const std::function<bool(int)>& keep) {
  TrackedFeatures out;
  std::vector<int> kept;
  for (int c = 0; c < 2; ++c) {
    out.camera[c].focal_px = t.camera[c].focal_px;
    for (size_t i = 0; i < t.feature_ids[c].size(); ++i) {
      if (!keep(t.feature_ids[c][i])) continue;
      out.camera[c].model_points.push_back(t.camera[c].model_points[i]);
      out.camera[c].normalized_points.push_back(t.camera[c].normalized_points[i]);
      out.feature_ids[c].push_back(t.feature_ids[c][i]);
      out.pixels[c].push_back(t.pixels[c][i]);
      out.scores[c].push_back(t.scores[c][i]);
      out.textures[c].push_back(t.textures[c][i]);
      kept.push_back(t.feature_ids[c][i]);
    }
  }
  std::sort(kept.begin(), kept.end());
  out.n_features = static_cast<int>(std::unique(kept.begin(), kept.end()) - kept.begin());
  return out;
}

}  // namespace gazeflow
