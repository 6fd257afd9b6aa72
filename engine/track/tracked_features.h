// From the NCC results of a frame's tracking jobs to the 2D-3D correspondences of each camera
// (§5.1): per feature and camera the cluster texture that correlates best (eq. 5.7), accepted
// when every size clears the tracking threshold h_tc (eq. 4.9, 0.7 for tracking).
#pragma once
#include <functional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/geometry/projection.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pose/pose_estimator.h"
#include "kernels/ncc.h"

namespace gazeflow {

// What one tracking job searched: a texture of a feature's cluster in one camera.
struct TrackSlot {
  int feature_id = -1;
  Camera camera = Camera::kRight;
  int texture_index = 0;  // index in the feature's cluster
};

struct TrackedFeatures {
  CameraObservations camera[2];      // [Camera]: model points and normalized image points
  std::vector<int> feature_ids[2];   // the feature of each observation
  std::vector<cv::Point2d> pixels[2];  // the tracked (distorted) pixel of each observation
  std::vector<float> scores[2];      // the combined correlation r of each observation
  std::vector<int> textures[2];      // the cluster index of the texture that won (eq. 5.7)
  int n_features = 0;                // features accepted in at least one camera
};

// slots[i] describes the job whose result is results[i]. Observations follow model order.
TrackedFeatures collect_tracked_features(const StereoRig& rig, const FaceModel& model,
                                         std::span<const TrackSlot> slots,
                                         std::span<const NccResult> results, float threshold);

// The observations of `tracked` whose feature `keep` accepts (same order).
TrackedFeatures select_tracked_features(const TrackedFeatures& tracked,
                                        const std::function<bool(int feature_id)>& keep);

}  // namespace gazeflow
