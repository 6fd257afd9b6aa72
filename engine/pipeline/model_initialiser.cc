// §4.1: face boxes, grid Harris corners, stereo matching; §4.2: triangulation + model.
#include "engine/pipeline/model_initialiser.h"

#include <cmath>

#include "engine/geometry/epipolar.h"
#include "engine/geometry/projection.h"
#include "engine/geometry/triangulation.h"
#include "engine/match/grid_corners.h"
#include "engine/match/patch.h"
#include "engine/match/stereo_matcher.h"
#include "engine/model/face_regions.h"
#include "engine/model/model_builder.h"
#include "engine/pipeline/detection_hypothesis.h"
#include "engine/pipeline/tracker_options.h"

namespace gazeflow {

const char* init_outcome_name(InitOutcome o) {
  switch (o) {
    case InitOutcome::kOk: return "ok";
    case InitOutcome::kNoFace: return "no frontal face in both cameras";
    case InitOutcome::kFewCorners: return "too few corners on the face";
    case InitOutcome::kFewMatches: return "too few stereo matches";
    case InitOutcome::kModelRejected: return "model rejected (cylinder fit or too few features)";
    case InitOutcome::kNotFrontal: return "face not frontal (head axis off the detected face centre)";
  }
  return "?";
}

Status initialise_model(const StereoRig& rig, const TrackerOptions& o, FaceDetector& detector,
                        const StereoFrame& frame, NccKernel& kernel, std::mt19937& rng,
                        FaceModel* model, InitOutcome* outcome) {
  auto done = [&](InitOutcome why) {
    *outcome = why;
    return Status::Ok();
  };
  auto boxes = detector.detect_stereo(frame.right, frame.left, o.face_widen_px);
  if (!boxes) return done(InitOutcome::kNoFace);
  const std::vector<cv::Point2f> corners =
      grid_corners(frame.right, boxes->right, o.grid_cells, o.corners_per_cell);
  if (static_cast<int>(corners.size()) < o.min_corners_per_cell * o.grid_cells * o.grid_cells)
    return done(InitOutcome::kFewCorners);

  // The match must fall in the left face box: the band is cut to it (§4.1.2).
  const cv::Rect left_box = boxes->left;
  EpipolarBandOptions band;
  WindowFn forward = [&](const cv::Point2f& p) {
    std::vector<cv::Rect> out;
    for (const cv::Rect& w : epipolar_search_windows(rig, Camera::kRight, p, band))
      if (cv::Rect c = w & left_box; c.area() > 0) out.push_back(c);
    return out;
  };
  WindowFn backward = [&](const cv::Point2f& p) {
    return epipolar_search_windows(rig, Camera::kLeft, p, band);
  };
  StereoMatchOptions mo;
  mo.sizes = o.stereo_sizes;
  mo.min_size_score = o.stereo_threshold;
  mo.rule = o.stereo_rule;
  std::vector<StereoMatch> matches;
  if (Status s = match_stereo(kernel, frame.right, frame.left, corners, forward, backward, mo,
                              &matches);
      !s.ok())
    return Status::Error("model creation: " + s.message());

  const int side = o.track_sizes().back();
  std::vector<ModelCandidate> candidates;
  for (const StereoMatch& m : matches) {
    if (!m.accepted()) continue;
    const TriangulatedPoint X = triangulate(rig, m.src, m.dst);
    if (!X.valid) continue;
    ModelCandidate c;
    c.X_right = X.X;
    c.right_px = m.src;
    c.left_px = m.dst;
    c.right_patch = cut_patch(frame.right, m.src, side);
    c.left_patch = cut_patch(frame.left, m.dst, side);
    c.reprojection_px = X.max_error_px();
    if (c.right_patch.empty() || c.left_patch.empty()) continue;
    candidates.push_back(std::move(c));
  }
  if (static_cast<int>(candidates.size()) < o.model.min_features)
    return done(InitOutcome::kFewMatches);
  FaceModel built;
  ModelBuildReport report;
  // build_face_model's errors are properties of the candidates (too few, no cylinder).
  if (!build_face_model(rig, candidates, frame.index, o.model, rng, &built, &report).ok())
    return done(InitOutcome::kModelRejected);
  // The rigid / deformable prior of each feature from its place in the detected face.
  for (size_t i = 0; i < candidates.size(); ++i)
    if (Feature* f = built.find_feature(report.feature_id[i]))
      f->region = region_in_face_box(candidates[i].right_px, boxes->right_detected);
  built.lower_face_y_mm = lower_face_height_mm(rig, built, boxes->right_detected);
  // §4.1 assumes the driver looks at the rig. Viola-Jones also fires on heads turned by
  // 30-40 deg, and a model built there would carry that rotation as its reference. On a
  // turned head the facial features (what the detector boxes) move off the head's axis
  // by about r sin(yaw), so the axis of the fitted cylinder must project near the centre
  // of the detection in both cameras.
  for (Camera cam : {Camera::kRight, Camera::kLeft}) {
    const cv::Rect& d = cam == Camera::kRight ? boxes->right_detected : boxes->left_detected;
    cv::Point2d axis_px;
    if (!project(rig, cam, built.centre_in_cam, &axis_px)) return done(InitOutcome::kNotFrontal);
    const double offset = std::abs(axis_px.x - (d.x + d.width / 2.0)) / d.width;
    // The left camera sees a frontal face (yaw 0 faces the right camera) turned by the
    // rig's convergence, so its limit is wider.
    if (offset > (cam == Camera::kRight ? o.max_axis_offset : o.max_axis_offset_left))
      return done(InitOutcome::kNotFrontal);
  }
  if (const std::optional<cv::Vec3d> p = detected_face_point(rig, *boxes))
    built.detected_face_offset = *p - built.centre_in_cam;
  *model = std::move(built);
  return done(InitOutcome::kOk);
}

}  // namespace gazeflow
