// Where to search for a model lost for long when the face detector sees a face again: the
// model at one of its views, placed where the two detections put the face. Searching the
// old model there before building a new one keeps the rotation reference across losses the
// view cycle of reacquisition.h cannot come back from (docs/pipeline.md "Keeping the rotation
// reference across long losses", docs/soak.md).
#pragma once
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/pipeline/face_detector.h"
#include "engine/pose/pose.h"
#include "engine/track/reacquisition.h"

namespace gazeflow {

// The centres of the two detections triangulated (right-camera frame, mm); nothing when the
// rays do not meet in front of both cameras.
std::optional<cv::Vec3d> detected_face_point(const StereoRig& rig, const FaceBoxes& boxes);

// The rotations tried in turn: the creation orientation first (Viola-Jones fires on near-
// frontal faces, and drivers look ahead again), then the keyframe views nearest to it, each
// at least options.min_separation_deg from the others, options.max_hypotheses in all.
std::vector<cv::Matx33d> detection_rotations(const FaceModel& model,
                                             const ReacquisitionOptions& options);

// The pose {R, p - R * model.detected_face_offset}: the face point where the detections put
// it. Nothing when the model has no offset (the creation detections did not triangulate).
std::optional<Pose> detection_hypothesis(const FaceModel& model, const cv::Matx33d& R,
                                         const cv::Vec3d& face_point);

}  // namespace gazeflow
