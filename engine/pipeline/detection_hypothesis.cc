// Detector-seeded re-acquisition hypotheses.
#include "engine/pipeline/detection_hypothesis.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "engine/geometry/rotation.h"
#include "engine/geometry/triangulation.h"

namespace gazeflow {

std::optional<cv::Vec3d> detected_face_point(const StereoRig& rig, const FaceBoxes& boxes) {
  auto centre = [](const cv::Rect& r) {
    return cv::Point2d(r.x + r.width / 2.0, r.y + r.height / 2.0);
  };
  const TriangulatedPoint X =
      triangulate(rig, centre(boxes.right_detected), centre(boxes.left_detected));
  if (!X.valid) return std::nullopt;
  return X.X;
}

std::vector<cv::Matx33d> detection_rotations(const FaceModel& model,
                                             const ReacquisitionOptions& o) {
  std::vector<cv::Matx33d> out{cv::Matx33d::eye()};
  std::vector<std::pair<double, const Keyframe*>> views;
  for (const Keyframe& k : model.keyframes)
    views.emplace_back(rotation_angle_deg(k.right_from_model.R, cv::Matx33d::eye()), &k);
  std::stable_sort(views.begin(), views.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [unused, k] : views) {
    if (static_cast<int>(out.size()) >= o.max_hypotheses) break;
    bool apart = true;
    for (const cv::Matx33d& R : out)
      apart &= rotation_angle_deg(R, k->right_from_model.R) >= o.min_separation_deg;
    if (apart) out.push_back(k->right_from_model.R);
  }
  return out;
}

std::optional<Pose> detection_hypothesis(const FaceModel& model, const cv::Matx33d& R,
                                         const cv::Vec3d& face_point) {
  const cv::Vec3d& d = model.detected_face_offset;
  if (!(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]))) return std::nullopt;
  return Pose{R, face_point - R * d};
}

}  // namespace gazeflow
