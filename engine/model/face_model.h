// The sparse 3D face model M = {X_i^(M), C_i} (thesis §4.2.2, eq. 4.17-4.20): feature points
// in the model frame, their texture clusters (eq. 4.19, 5.6), self-occlusion limits
// (§4.2.1), and the keyframes bundle adjustment refines (§5.4.2).
#pragma once
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"
#include "engine/model/cylinder.h"
#include "engine/pose/pose.h"

namespace gazeflow {

// One appearance sample of a feature (a "texture", §4.2.2).
struct Texture {
  cv::Mat patch;                   // CV_8UC1 square, side = the largest NCC size
  Camera camera = Camera::kRight;  // the camera it was captured from
  int frame = -1;                  // frame index of the capture
  Pose right_from_model;           // model pose at capture: its view (§5.2), the source of warping (§5.1.1)
};

// Yaw range, degrees, over which a feature counts as visible (§4.2.1).
struct OcclusionLimits {
  double min_yaw_deg = -60;
  double max_yaw_deg = 60;
  bool contains(double yaw_deg) const { return yaw_deg >= min_yaw_deg && yaw_deg <= max_yaw_deg; }
};

enum class FeatureOrigin { kInitialModel, kExtension };

// Where on the face a feature sits, as a prior on how rigidly it follows the skull: eyes and
// brows (gaze, blinks, brow raises) and the mouth, chin and lower cheeks (talking, smiling)
// move against it by millimetres; forehead, nose, cheekbones, temples and ears do not.
enum class FeatureRegion { kRigid, kDeformable };

struct FeatureProvenance {
  FeatureOrigin origin = FeatureOrigin::kInitialModel;
  int frame = -1;     // frame at which the feature was triangulated
  int keyframe = -1;  // Keyframe::id holding its first observations; -1 = none
};

struct Feature {
  int id = -1;                   // stable across model edits (assigned by add_feature)
  cv::Vec3d position{0, 0, 0};   // X_i^(M), model frame, mm (eq. 4.18)
  std::vector<Texture> cluster;  // C_i (eq. 4.19 at creation, grows by eq. 5.6)
  double azimuth_deg = 0;        // angle around the model's vertical axis from V0
  OcclusionLimits limits;        // usually azimuth +- the model's half range (§4.2.1)
  FeatureProvenance provenance;
  FeatureRegion region = FeatureRegion::kRigid;

  // §4.2.1: hidden once the head yaw (relative to model creation) leaves the limits.
  bool visible(const YawPitchRoll& head_rotation) const {
    return limits.contains(head_rotation.yaw_deg);
  }
};

// A named point of the face (eye centres and corners, chapter 6), model frame, mm.
struct Landmark {
  std::string name;
  cv::Vec3d position{0, 0, 0};
};

// A feature measured in one camera image of a keyframe (eq. 5.20: x_{i,t_k}^{r,l}).
struct Observation {
  int feature_id = -1;
  Camera camera = Camera::kRight;
  cv::Point2d pixel;
};

// A frame kept for bundle adjustment (§5.4.2): its pose P_{t_k} and the 2D measurements.
struct Keyframe {
  int id = -1;  // assigned by add_keyframe
  int frame = -1;
  Pose right_from_model;  // P_{t_k}: X_right = R * X_model + t
  std::vector<Observation> observations;
};

struct FaceModel {
  int init_frame = -1;               // frame of model creation (summary.json init_frame)
  cv::Vec3d centre_in_cam{0, 0, 0};  // m_o = (x_o, y_o, z_o) at creation (eq. 4.17)
  Cylinder cylinder;                 // fitted at creation, camera frame (§4.2.1)
  // V0: unit vector in the model's x-z plane along which the face looked at creation (the
  // thesis' "initial object pointing vector", §4.2.2); azimuths are measured from it.
  cv::Vec3d view_vector{0, 0, -1};
  double occlusion_half_range_deg = 60;  // §4.2.1: hidden beyond +-60 deg from V0
  // Model-frame height (y, down) below which the face is mouth, chin and jaw: the region prior
  // for features added later (NaN when unknown: everything new is then rigid).
  double lower_face_y_mm = std::nan("");
  // The creation frame's two face detections, their centres triangulated, minus m_o (model
  // frame, as R = I at creation); NaN when unknown. A later frontal detection places the
  // model from it (detection_hypothesis.h).
  cv::Vec3d detected_face_offset{std::nan(""), std::nan(""), std::nan("")};
  std::vector<Feature> features;         // ascending id
  std::vector<Landmark> landmarks;       // none until the eye stage adds them
  std::vector<Keyframe> keyframes;       // ascending id

  // The creation pose right_from_model: identity rotation, translation m_o (eq. 4.18).
  Pose initial_pose() const { return {cv::Matx33d::eye(), centre_in_cam}; }

  // Azimuth of a model-frame point around the vertical axis through the model origin,
  // measured from V0; positive in the sense of positive yaw (Ry(yaw) of docs/formats.md), so a
  // feature at azimuth a faces V0 again when the head yaw is a.
  double azimuth_deg(const cv::Vec3d& X_model) const;
  // azimuth +- occlusion_half_range_deg.
  OcclusionLimits occlusion_limits(const cv::Vec3d& X_model) const;

  // Appends a feature as given (set azimuth_deg and limits first, e.g. from
  // azimuth_deg() / occlusion_limits()), assigning the next id. Returns the id.
  int add_feature(Feature feature);
  int add_keyframe(Keyframe keyframe);
  // Removes a feature and its observations; a keyframe left without observations goes too,
  // except the first (the creation keyframe, BA's gauge, §5.4.2). False if there is no such
  // feature.
  bool remove_feature(int id);
  // Removes a keyframe other than the first; false if there is no such one.
  bool remove_keyframe(int id);
  const Feature* find_feature(int id) const;
  Feature* find_feature(int id);
  // Ids of the features visible at a head rotation (relative to creation).
  std::vector<int> visible_features(const YawPitchRoll& head_rotation) const;
  // Same for a tracked pose: the model frame is the creation camera frame, so the rotation
  // of right_from_model is the rotation relative to creation.
  std::vector<int> visible_features(const Pose& right_from_model) const {
    return visible_features(ypr_from_rotation(right_from_model.R));
  }

 private:
  int next_feature_id_ = 0;
  int next_keyframe_id_ = 0;
};

}  // namespace gazeflow
