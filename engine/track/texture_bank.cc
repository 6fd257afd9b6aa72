// Atlas slots per texture and camera, nearest-view selection (eq. 5.7) and warping (§5.1.1).
#include "engine/track/texture_bank.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/track/patch_warp.h"
#include "engine/track/view_direction.h"

namespace gazeflow {

Status TextureBankOptions::Check() const {
  if (sizes.empty()) return Status::Error("texture bank: tracking sizes must not be empty");
  if (!(min_warp >= 0)) return Status::Error("texture bank: min_warp must be >= 0");
  if (textures_per_search < 1)
    return Status::Error("texture bank: textures_per_search must be >= 1");
  return Status::Ok();
}

TextureBank::TextureBank(const StereoRig& rig, const TextureBankOptions& options)
    : rig_(rig), options_(options) {}

std::vector<TextureBank::TextureSlots>* TextureBank::slots_of(int feature_id) {
  if (feature_id < 0) return nullptr;
  if (static_cast<size_t>(feature_id) >= slots_.size()) slots_.resize(feature_id + 1);
  return &slots_[feature_id];
}

Status TextureBank::load(const FaceModel& model, NccKernel& kernel) {
  if (Status s = release(kernel); !s.ok()) return s;
  for (const Feature& f : model.features)
    if (Status s = sync(f, kernel); !s.ok()) return s;
  return Status::Ok();
}

Status TextureBank::sync(const Feature& feature, NccKernel& kernel) {
  std::vector<TextureSlots>* slots = slots_of(feature.id);
  if (!slots) return Status::Error("texture bank: feature without an id");
  while (slots->size() < feature.cluster.size()) {
    const Texture& t = feature.cluster[slots->size()];
    TextureSlots ts;
    for (Slot& s : ts) {
      if (Status st = kernel.add_texture({t.patch, options_.sizes}, &s.id); !st.ok()) {
        for (const Slot& added : ts)
          if (added.id >= 0) kernel.remove_texture(added.id).ok();  // the add error is the one reported
        return Status::Error("texture bank: feature " + std::to_string(feature.id) + ": " +
                             st.message());
      }
    }
    slots->push_back(ts);
  }
  return Status::Ok();
}

Status TextureBank::remove(int feature_id, NccKernel& kernel) {
  if (feature_id < 0 || static_cast<size_t>(feature_id) >= slots_.size()) return Status::Ok();
  Status first;
  for (TextureSlots& ts : slots_[feature_id])
    for (Slot& s : ts) {
      if (s.id < 0) continue;
      if (Status st = kernel.remove_texture(s.id); !st.ok() && first.ok()) first = st;
      s.id = -1;
    }
  slots_[feature_id].clear();
  return first;
}

Status TextureBank::release(NccKernel& kernel) {
  Status first;
  for (size_t i = 0; i < slots_.size(); ++i)
    if (Status st = remove(static_cast<int>(i), kernel); !st.ok() && first.ok()) first = st;
  slots_.clear();
  return first;
}

int TextureBank::slots() const {
  int n = 0;
  for (const auto& f : slots_) n += 2 * static_cast<int>(f.size());
  return n;
}

std::vector<int> TextureBank::nearest(const Feature& f, Camera camera,
                                      const Pose& right_from_model) const {
  const cv::Vec3d v = view_direction(rig_, f.position, camera, right_from_model);
  std::vector<std::pair<double, int>> order;
  for (size_t k = 0; k < f.cluster.size(); ++k) {
    const Texture& t = f.cluster[k];
    order.emplace_back(-v.dot(view_direction(rig_, f.position, t.camera, t.right_from_model)),
                       static_cast<int>(k));
  }
  std::sort(order.begin(), order.end());
  if (static_cast<int>(order.size()) > options_.textures_per_search)
    order.resize(options_.textures_per_search);
  std::vector<int> out;
  for (const auto& [unused, k] : order) out.push_back(k);
  return out;
}

Status TextureBank::warped_slot(const Feature& f, int k, Camera camera,
                                const Pose& right_from_model, NccKernel& kernel, int* id) {
  std::vector<TextureSlots>* slots = slots_of(f.id);
  if (!slots || k < 0 || static_cast<size_t>(k) >= slots->size() ||
      static_cast<size_t>(k) >= f.cluster.size())
    return Status::Error("texture bank: feature " + std::to_string(f.id) + " texture " +
                         std::to_string(k) + " is not in the atlas");
  Slot& slot = (*slots)[k][static_cast<int>(camera)];
  *id = slot.id;
  if (!options_.warp) return Status::Ok();
  const Texture& t = f.cluster[k];
  // The cylinder's outward normal at the feature (its axis runs through the model origin).
  cv::Vec3d n(f.position[0], 0, f.position[2]);
  if (cv::norm(n) < 1e-6) n = {0, 0, -1};
  cv::Matx22d A;
  if (!texture_warp(rig_, f.position, n, t.camera, t.right_from_model, camera, right_from_model,
                    &A))
    A = cv::Matx22d::eye();
  if (warp_strength(A) < options_.min_warp) A = cv::Matx22d::eye();
  // Re-warp only when the view has changed noticeably since the slot was last written.
  const cv::Matx22d d = A - slot.A;
  if (std::max({std::abs(d(0, 0)), std::abs(d(0, 1)), std::abs(d(1, 0)), std::abs(d(1, 1))}) <
      options_.min_warp)
    return Status::Ok();
  cv::Mat warped;
  if (A == cv::Matx22d::eye()) warped = t.patch;
  else warp_texture(t.patch, A, &warped);
  if (Status s = kernel.update_texture(slot.id, warped); !s.ok())
    return Status::Error("texture bank: feature " + std::to_string(f.id) + ": " + s.message());
  slot.A = A;
  return Status::Ok();
}

}  // namespace gazeflow
