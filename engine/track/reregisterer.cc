// Re-registering by view change (§5.2, simplified: one camera's own view, 10 deg steps).
#include "engine/track/reregisterer.h"

#include <cmath>

#include "engine/geometry/projection.h"
#include "engine/match/patch.h"
#include "engine/track/view_direction.h"

namespace gazeflow {

Status ReregisterOptions::Check() const {
  if (!(view_change_deg > 0)) return Status::Error("re-registering: view_change_deg must be > 0");
  if (max_cluster < 2) return Status::Error("re-registering: max_cluster must be >= 2");
  return Status::Ok();
}

Reregisterer::Reregisterer(const StereoRig& rig, const ReregisterOptions& options, int patch_side)
    : rig_(rig), options_(options), patch_side_(patch_side) {}

void Reregisterer::update(const StereoFrame& frame, const Pose& pose, double confidence,
                          FaceModel* model, std::vector<int>* grown) const {
  grown->clear();
  if (confidence < options_.min_confidence) return;
  const double cos_limit = std::cos(options_.view_change_deg * M_PI / 180);
  const YawPitchRoll ypr = ypr_from_rotation(pose.R);
  for (Feature& f : model->features) {
    if (static_cast<int>(f.cluster.size()) >= options_.max_cluster) continue;
    if (!f.visible(ypr)) continue;
    for (Camera c : {Camera::kRight, Camera::kLeft}) {
      const cv::Vec3d v = view_direction(rig_, f.position, c, pose);
      bool covered = false;
      for (const Texture& t : f.cluster)
        covered |= v.dot(view_direction(rig_, f.position, t.camera, t.right_from_model)) > cos_limit;
      if (covered) continue;
      cv::Point2d px;
      if (!project(rig_, c, pose.apply(f.position), &px)) continue;
      Texture t;
      t.patch = cut_patch(c == Camera::kRight ? frame.right : frame.left, px, patch_side_);
      if (t.patch.empty()) continue;
      t.camera = c;
      t.frame = frame.index;
      t.right_from_model = pose;
      f.cluster.push_back(std::move(t));
      grown->push_back(f.id);
      break;  // one new texture per feature and frame
    }
  }
}

}  // namespace gazeflow
