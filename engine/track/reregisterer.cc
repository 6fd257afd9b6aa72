// Re-registering (§5.2): the thesis' mixed-view timing, or a fixed view-change step.
#include "engine/track/reregisterer.h"

#include <algorithm>
#include <cmath>

#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"
#include "engine/match/patch.h"
#include "engine/track/view_direction.h"

namespace gazeflow {

Status ReregisterOptions::Check() const {
  if (!(mixed_view_tolerance > 0 && mixed_view_tolerance < 1))
    return Status::Error("re-registering: mixed_view_tolerance must be in (0, 1)");
  if (!(view_change_deg > 0)) return Status::Error("re-registering: view_change_deg must be > 0");
  if (!(across_baseline_fraction >= 0 && across_baseline_fraction <= 1))
    return Status::Error("re-registering: across_baseline_fraction must be in [0, 1]");
  if (!(max_capture_speed_deg >= 0))
    return Status::Error("re-registering: max_capture_speed_deg must be >= 0");
  if (max_cluster < 2) return Status::Error("re-registering: max_cluster must be >= 2");
  return Status::Ok();
}

Reregisterer::Reregisterer(const StereoRig& rig, const ReregisterOptions& options, int patch_side)
    : rig_(rig), options_(options), patch_side_(patch_side) {}

void Reregisterer::reset(const FaceModel& model) {
  const cv::Vec3d m = model.centre_in_cam;
  const cv::Vec3d a = camera_centre(rig_, Camera::kRight) - m, b = camera_centre(rig_, Camera::kLeft) - m;
  theta_c_deg_ = angle_between_deg(a / cv::norm(a), b / cv::norm(b));
}

double Reregisterer::mixed_view_mismatch(const FaceModel& model, const Pose& pose, int c) const {
  const YawPitchRoll ypr = ypr_from_rotation(pose.R);
  double sum = 0;
  int n = 0;
  for (const Feature& f : model.features) {
    if (!f.visible(ypr)) continue;
    const cv::Vec3d v = view_direction(rig_, f.position, static_cast<Camera>(c), pose);
    double best = 180;
    for (const Texture& t : f.cluster)
      if (static_cast<int>(t.camera) != c)
        best = std::min(best, angle_between_deg(
                                  v, view_direction(rig_, f.position, t.camera, t.right_from_model)));
    if (best < 180) {
      sum += best;
      ++n;
    }
  }
  return n ? sum / n : -1;
}

void Reregisterer::update(const StereoFrame& frame, const Pose& pose, const Pose& next,
                          double confidence, FaceModel* model, std::vector<int>* grown,
                          bool* mixed_view) const {
  grown->clear();
  if (mixed_view) *mixed_view = false;
  if (confidence < options_.min_confidence) return;
  if (options_.max_capture_speed_deg > 0 &&
      rotation_angle_deg(pose.R, next.R) > options_.max_capture_speed_deg)
    return;
  // The gap a camera's view may have to every texture of the cluster before it captures one.
  double gap_deg = options_.view_change_deg;
  if (options_.policy == ReregisterPolicy::kMixedView) {
    // eq. 5.9-5.10: a camera sees what the other camera's textures show, and will see it
    // less well at the next frame: the minimum of the summed mismatch.
    bool moment = false;
    for (int c = 0; c < 2; ++c) {
      const double now = mixed_view_mismatch(*model, pose, c);
      moment |= now >= 0 && now < options_.mixed_view_tolerance * theta_c_deg_ &&
                mixed_view_mismatch(*model, next, c) >= now;
    }
    if (mixed_view) *mixed_view = moment;
    // At a mixed-view moment every view not covered within theta_c / 2 is captured (each
    // texture then serves +- theta_c / 2, eq. 5.11); otherwise only views more than theta_c
    // from every texture, or more than across_baseline_fraction * theta_c across the
    // baseline (pitch), which no camera anticipates.
    gap_deg = moment ? theta_c_deg_ / 2 : theta_c_deg_;
  }
  const double cos_gap = std::cos(gap_deg * M_PI / 180);
  // The baseline in the model frame: offsets along it are what the other camera anticipates.
  const bool across = options_.policy == ReregisterPolicy::kMixedView &&
                      options_.across_baseline_fraction > 0;
  const double sin_across = std::sin(options_.across_baseline_fraction * theta_c_deg_ * M_PI / 180);
  const cv::Vec3d baseline = camera_centre(rig_, Camera::kLeft) - camera_centre(rig_, Camera::kRight);
  const cv::Vec3d b_model = pose.R.t() * (baseline / cv::norm(baseline));
  const YawPitchRoll ypr = ypr_from_rotation(pose.R);
  for (Feature& f : model->features) {
    if (static_cast<int>(f.cluster.size()) >= options_.max_cluster) continue;
    if (!f.visible(ypr)) continue;
    for (Camera c : {Camera::kRight, Camera::kLeft}) {
      const cv::Vec3d v = view_direction(rig_, f.position, c, pose);
      cv::Vec3d w = v.cross(b_model);  // across the baseline, seen from the feature
      const double nw = cv::norm(w);
      if (nw > 1e-9) w /= nw;
      bool covered = false;
      for (const Texture& t : f.cluster) {
        const cv::Vec3d u = view_direction(rig_, f.position, t.camera, t.right_from_model);
        covered |= u.dot(v) > cos_gap && (!across || nw <= 1e-9 || std::abs(u.dot(w)) <= sin_across);
      }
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
