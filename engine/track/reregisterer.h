// Feature re-registering (§5.2): captures new textures of the model features as the head
// turns, so that tracking always has a texture seen from near the current view.
#pragma once
#include <vector>

#include "base/status.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pipeline/stereo_frame.h"
#include "engine/pose/pose.h"

namespace gazeflow {

struct ReregisterOptions {
  // After a pose at least this confident, a visible feature seen from a direction more than
  // view_change_deg from every texture in its cluster gets a new texture, cut at its model
  // projection (not at its tracked position, which limits drift).
  double view_change_deg = 10;
  double min_confidence = 0.5;
  int max_cluster = 8;  // textures per feature at most

  Status Check() const;
};

class Reregisterer {
 public:
  // patch_side: the textures' side, the largest tracking size.
  Reregisterer(const StereoRig& rig, const ReregisterOptions& options, int patch_side);

  // Called after every tracked frame with its pose; appends new textures to the clusters of
  // `model` (at most one per feature and frame) and lists the features whose cluster grew.
  void update(const StereoFrame& frame, const Pose& right_from_model, double confidence,
              FaceModel* model, std::vector<int>* grown) const;

 private:
  StereoRig rig_;
  ReregisterOptions options_;
  int patch_side_;
};

}  // namespace gazeflow
