// Face model bookkeeping: feature/keyframe ids, azimuths from V0 and occlusion limits
// (§4.2.1-4.2.2).
#include "engine/model/face_model.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

double FaceModel::azimuth_deg(const cv::Vec3d& X_model) const {
  // In the x-z plane a direction d(a) = (sin a, -cos a) rotated by Ry(yaw) becomes
  // d(a - yaw); with V0 = d(0) the azimuth of p is atan2(V0 x p, V0 . p) using the 2D
  // cross product v_x p_z - v_z p_x, which has that sign.
  const double vx = view_vector[0], vz = view_vector[2];
  const double px = X_model[0], pz = X_model[2];
  return std::atan2(vx * pz - vz * px, vx * px + vz * pz) * 180.0 / M_PI;
}

OcclusionLimits FaceModel::occlusion_limits(const cv::Vec3d& X_model) const {
  const double a = azimuth_deg(X_model);
  return {a - occlusion_half_range_deg, a + occlusion_half_range_deg};
}

int FaceModel::add_feature(Feature feature) {
  feature.id = next_feature_id_++;
  features.push_back(std::move(feature));
  return features.back().id;
}

int FaceModel::add_keyframe(Keyframe keyframe) {
  keyframe.id = next_keyframe_id_++;
  keyframes.push_back(std::move(keyframe));
  return keyframes.back().id;
}

bool FaceModel::remove_feature(int id) {
  const size_t before = features.size();
  std::erase_if(features, [id](const Feature& f) { return f.id == id; });
  if (features.size() == before) return false;
  for (Keyframe& k : keyframes)
    std::erase_if(k.observations, [id](const Observation& o) { return o.feature_id == id; });
  for (size_t k = keyframes.size(); k-- > 1;)
    if (keyframes[k].observations.empty()) keyframes.erase(keyframes.begin() + k);
  return true;
}

bool FaceModel::remove_keyframe(int id) {
  for (size_t k = 1; k < keyframes.size(); ++k)
    if (keyframes[k].id == id) {
      keyframes.erase(keyframes.begin() + k);
      return true;
    }
  return false;
}

const Feature* FaceModel::find_feature(int id) const {
  // Ids are assigned in increasing order and features are only appended or erased.
  const auto it = std::lower_bound(features.begin(), features.end(), id,
                                   [](const Feature& f, int v) { return f.id < v; });
  return it != features.end() && it->id == id ? &*it : nullptr;
}

Feature* FaceModel::find_feature(int id) {
  return const_cast<Feature*>(static_cast<const FaceModel*>(this)->find_feature(id));
}

std::vector<int> FaceModel::visible_features(const YawPitchRoll& head_rotation) const {
  std::vector<int> ids;
  for (const Feature& f : features)
    if (f.visible(head_rotation)) ids.push_back(f.id);
  return ids;
}

}  // namespace gazeflow
