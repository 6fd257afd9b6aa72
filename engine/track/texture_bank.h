// The NCC-atlas side of the model's texture clusters (§5.2, eq. 5.6-5.7): every texture of
// every feature has one atlas slot per camera, holding it warped to that camera's predicted
// view (§5.1.1); the bank picks the textures captured nearest to a view for tracking.
//
//   TextureBank bank(rig, options);
//   bank.load(model, kernel);                         // after model creation
//   for (int k : bank.nearest(f, cam, predicted))      // eq. 5.7 candidates
//     bank.warped_slot(f, k, cam, predicted, kernel, &slot);  // -> NccJob::texture
#pragma once
#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pose/pose.h"
#include "kernels/ncc.h"

namespace gazeflow {

struct TextureBankOptions {
  std::vector<int> sizes{21, 41, 61};  // §7.4.1 tracking sizes: the atlas textures' NCC sizes
  // §5.1.1: warp each texture to the predicted view (affine, from the feature's tangent plane
  // on the model cylinder) once the warp differs from identity by more than min_warp.
  bool warp = true;
  double min_warp = 0.03;
  // Textures captured nearest to the predicted view correlated per feature and camera; the
  // best of them is the eq. 5.7 choice.
  int textures_per_search = 2;

  Status Check() const;
};

class TextureBank {
 public:
  TextureBank(const StereoRig& rig, const TextureBankOptions& options);

  // Uploads every texture of `model`, replacing what the bank held (releases it first).
  Status load(const FaceModel& model, NccKernel& kernel);
  // Uploads the textures of `feature` the bank does not hold yet: a new feature, or textures
  // appended to its cluster by re-registering.
  Status sync(const Feature& feature, NccKernel& kernel);
  // Removes a feature's slots (a dropped feature).
  Status remove(int feature_id, NccKernel& kernel);
  // Removes every slot.
  Status release(NccKernel& kernel);

  // Cluster indices of the textures of `feature` captured nearest in view direction to
  // camera `camera` at `right_from_model`, best first, at most textures_per_search.
  std::vector<int> nearest(const Feature& feature, Camera camera,
                           const Pose& right_from_model) const;
  // The atlas id of texture k of `feature` for `camera`, warped to that camera's view at
  // `right_from_model`; the slot is re-written only when its warp changed by > min_warp.
  Status warped_slot(const Feature& feature, int k, Camera camera, const Pose& right_from_model,
                     NccKernel& kernel, int* id);

  int slots() const;  // atlas slots held

 private:
  struct Slot {
    int id = -1;
    cv::Matx22d A = cv::Matx22d::eye();  // the warp the slot currently holds
  };
  using TextureSlots = std::array<Slot, 2>;  // [camera]
  std::vector<TextureSlots>* slots_of(int feature_id);

  StereoRig rig_;
  TextureBankOptions options_;
  std::vector<std::vector<TextureSlots>> slots_;  // [feature id][texture index]
};

}  // namespace gazeflow
