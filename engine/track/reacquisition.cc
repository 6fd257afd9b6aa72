// Re-acquisition hypotheses from the model's views.
#include "engine/track/reacquisition.h"

#include <algorithm>

#include "engine/geometry/rotation.h"

namespace gazeflow {

Status ReacquisitionOptions::Check() const {
  if (max_hypotheses < 2) return Status::Error("re-acquisition: max_hypotheses must be >= 2");
  if (!(min_separation_deg >= 0))
    return Status::Error("re-acquisition: min_separation_deg must be >= 0");
  return Status::Ok();
}

std::vector<Pose> reacquisition_hypotheses(const FaceModel& model, const Pose& last,
                                           const ReacquisitionOptions& o) {
  std::vector<Pose> out{last, model.initial_pose()};
  std::vector<std::pair<double, const Keyframe*>> views;
  for (const Keyframe& k : model.keyframes)
    views.emplace_back(rotation_angle_deg(k.right_from_model.R, last.R), &k);
  std::stable_sort(views.begin(), views.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [unused, k] : views) {
    if (static_cast<int>(out.size()) >= o.max_hypotheses) break;
    bool apart = true;
    for (const Pose& p : out)
      apart &= rotation_angle_deg(p.R, k->right_from_model.R) >= o.min_separation_deg;
    if (apart) out.push_back({k->right_from_model.R, last.t});
  }
  return out;
}

Pose reacquisition_hypothesis(const FaceModel& model, const Pose& last, int lost_frames,
                              bool short_loss, const ReacquisitionOptions& o) {
  if (short_loss) return lost_frames % 2 == 1 ? model.initial_pose() : last;
  const std::vector<Pose> h = reacquisition_hypotheses(model, last, o);
  return h[static_cast<size_t>(std::max(lost_frames - 1, 0)) % h.size()];
}

}  // namespace gazeflow
