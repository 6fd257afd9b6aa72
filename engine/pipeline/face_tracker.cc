// Per-session tracking loop (thesis Fig. 5.1): predict, search the visible model features in
// both cameras with the best texture of their cluster (eq. 5.7), RANSAC pose (§5.3), loss
// handling and re-acquisition (§1.5).
#include "engine/pipeline/face_tracker.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>

#include "engine/geometry/projection.h"
#include "engine/pipeline/face_detector.h"
#include "engine/pipeline/model_initialiser.h"
#include "engine/pose/camera_points.h"
#include "engine/track/patch_warp.h"

namespace gazeflow {

Status TrackerOptions::Check() const {
  if (track_sizes.empty() || stereo_sizes.empty())
    return Status::Error("patch sizes must not be empty");
  if (search_radius_px < 1 || grid_cells < 1 || corners_per_cell < 1 || min_inliers < 4)
    return Status::Error("search radius, grid and inlier minimum must be positive");
  if (Status s = model.Check(); !s.ok()) return s;
  return pose.Check();
}

Status FaceTracker::Create(const StereoRig& rig, const TrackerOptions& options,
                           std::unique_ptr<FaceTracker>* out) {
  if (Status s = options.Check(); !s.ok()) return Status::Error("tracker options: " + s.message());
  std::unique_ptr<FaceTracker> t(new FaceTracker(rig, options));
  if (Status s = FaceDetector::Create(options.face_cascade, options.detect_downscale, &t->detector_);
      !s.ok())
    return s;
  *out = std::move(t);
  return Status::Ok();
}

FaceTracker::FaceTracker(const StereoRig& rig, const TrackerOptions& options)
    : rig_(rig), options_(options), rng_(options.seed) {}

FaceTracker::~FaceTracker() = default;

bool FaceTracker::try_initialise(const StereoFrame& frame, NccKernel& kernel) {
  FaceModel m;
  stats_.last_init = initialise_model(rig_, options_, *detector_, frame, kernel, rng_, &m);
  if (stats_.last_init != InitOutcome::kOk) return false;
  if (has_model_) release(kernel);  // the new model replaces the old one
  // One atlas slot per texture and camera: each camera gets the texture warped to its view.
  slots_.assign(m.features.size(), {});
  for (size_t i = 0; i < m.features.size(); ++i) {
    slots_[i].resize(m.features[i].cluster.size());
    for (size_t k = 0; k < m.features[i].cluster.size(); ++k) {
      Texture& t = m.features[i].cluster[k];
      t.right_from_model = m.initial_pose();
      for (int c = 0; c < 2; ++c)
        if (!kernel.add_texture({t.patch, options_.track_sizes}, &slots_[i][k][c].id).ok())
          slots_[i][k][c].id = -1;
      t.kernel_texture_id = slots_[i][k][static_cast<int>(t.camera)].id;
    }
  }
  model_ = std::move(m);
  has_model_ = true;
  history_.assign(1, {frame.index, model_.initial_pose()});
  if (stats_.init_frame < 0) stats_.init_frame = frame.index;
  ++stats_.models_built;
  state_ = TrackerState::kTracking;
  lost_frames_ = 0;
  return true;
}

void FaceTracker::release(NccKernel& kernel) {
  for (auto& feature : slots_)
    for (auto& texture : feature)
      for (WarpSlot& slot : texture)
        if (slot.id >= 0) kernel.remove_texture(slot.id);
  slots_.clear();
  for (Feature& f : model_.features)
    for (Texture& t : f.cluster) t.kernel_texture_id = -1;
}

int FaceTracker::warped_texture(NccKernel& kernel, size_t i, size_t k, Camera c, const Pose& pose) {
  WarpSlot& slot = slots_[i][k][static_cast<int>(c)];
  if (slot.id < 0 || !options_.warp_textures) return slot.id;
  const Feature& f = model_.features[i];
  const Texture& t = f.cluster[k];
  // The cylinder's outward normal at the feature (its axis runs through the model origin).
  cv::Vec3d n(f.position[0], 0, f.position[2]);
  if (cv::norm(n) < 1e-6) n = {0, 0, -1};
  cv::Matx22d A;
  if (!texture_warp(rig_, f.position, n, t.camera, t.right_from_model, c, pose, &A))
    A = cv::Matx22d::eye();
  if (warp_strength(A) < options_.min_warp) A = cv::Matx22d::eye();
  // Re-warp only when the view has changed noticeably since the slot was last written.
  cv::Matx22d d = A - slot.A;
  if (std::max({std::abs(d(0, 0)), std::abs(d(0, 1)), std::abs(d(1, 0)), std::abs(d(1, 1))}) <
      options_.min_warp)
    return slot.id;
  cv::Mat warped;
  if (A == cv::Matx22d::eye()) warped = t.patch;
  else warp_texture(t.patch, A, &warped);
  if (kernel.update_texture(slot.id, warped).ok()) slot.A = A;
  return slot.id;
}

// Constant-velocity prediction from the last two poses (rotation through axis-angle).
Pose FaceTracker::predict(int frame) const {
  const auto& [f2, p2] = history_.back();
  if (history_.size() < 2) return p2;
  const auto& [f1, p1] = history_[history_.size() - 2];
  const double k = std::min(3.0, double(frame - f2) / std::max(1, f2 - f1));
  cv::Vec3d w;
  cv::Rodrigues(p2.R * p1.R.t(), w);
  cv::Matx33d dR;
  cv::Rodrigues(w * k, dR);
  return {dR * p2.R, p2.t + k * (p2.t - p1.t)};
}

cv::Vec3d FaceTracker::view_direction(const cv::Vec3d& X, Camera c, const Pose& pose) const {
  const cv::Vec3d d = pose.R.t() * (camera_centre(rig_, c) - pose.apply(X));
  return d / cv::norm(d);
}

void FaceTracker::reregister(const StereoFrame& frame, NccKernel& kernel, const Pose& pose) {
  const int side = options_.track_sizes.back(), h = side / 2;
  const double cos_limit = std::cos(options_.reregister_deg * M_PI / 180);
  for (size_t i = 0; i < model_.features.size(); ++i) {
    Feature& f = model_.features[i];
    if (static_cast<int>(f.cluster.size()) >= options_.max_cluster) continue;
    if (!f.visible(ypr_from_rotation(pose.R))) continue;
    for (Camera c : {Camera::kRight, Camera::kLeft}) {
      const cv::Vec3d v = view_direction(f.position, c, pose);
      bool covered = false;
      for (const Texture& t : f.cluster)
        covered |= v.dot(view_direction(f.position, t.camera, t.right_from_model)) > cos_limit;
      if (covered) continue;
      cv::Point2d px;
      if (!project(rig_, c, pose.apply(f.position), &px)) continue;
      const cv::Mat& img = c == Camera::kRight ? frame.right : frame.left;
      const cv::Rect r(cvRound(px.x) - h, cvRound(px.y) - h, side, side);
      if ((r & cv::Rect(0, 0, img.cols, img.rows)) != r) continue;
      Texture t;
      t.patch = img(r).clone();
      t.camera = c;
      t.pose_at_capture = ypr_from_rotation(pose.R);
      t.frame = frame.index;
      t.right_from_model = pose;
      std::array<WarpSlot, 2> slots;
      bool ok = true;
      for (int k = 0; k < 2; ++k) ok &= kernel.add_texture({t.patch, options_.track_sizes}, &slots[k].id).ok();
      if (!ok) {
        for (auto& sl : slots)
          if (sl.id >= 0) kernel.remove_texture(sl.id);
        continue;
      }
      t.kernel_texture_id = slots[static_cast<int>(c)].id;
      f.cluster.push_back(std::move(t));
      slots_[i].push_back(slots);
      break;  // one new texture per feature and frame
    }
  }
}

void FaceTracker::add_jobs(const Pose& pose, int radius, NccKernel& kernel, TrackRequest* req) {
  const YawPitchRoll ypr = ypr_from_rotation(pose.R);
  for (size_t i = 0; i < model_.features.size(); ++i) {
    const Feature& f = model_.features[i];
    if (!f.visible(ypr)) continue;  // §4.2.1 self-occlusion
    const cv::Vec3d X = pose.apply(f.position);
    for (Camera cam : {Camera::kRight, Camera::kLeft}) {
      cv::Point2d px;
      if (!project(rig_, cam, X, &px)) continue;
      const cv::Rect window(cvRound(px.x) - radius, cvRound(px.y) - radius, 2 * radius + 1,
                            2 * radius + 1);
      if ((window & cv::Rect(0, 0, rig_.image_width, rig_.image_height)).area() == 0) continue;
      // eq. 5.7 over the textures captured nearest to this view (all while the cluster is
      // small): the best of them is taken in finish().
      std::vector<std::pair<double, size_t>> order;
      const cv::Vec3d v = view_direction(f.position, cam, pose);
      for (size_t k = 0; k < f.cluster.size(); ++k)
        order.emplace_back(-v.dot(view_direction(f.position, f.cluster[k].camera,
                                                 f.cluster[k].right_from_model)), k);
      std::sort(order.begin(), order.end());
      if (static_cast<int>(order.size()) > options_.textures_per_search)
        order.resize(options_.textures_per_search);
      for (const auto& [unused, k] : order) {
        const int id = warped_texture(kernel, i, k, cam, pose);
        if (id < 0) continue;
        req->jobs.push_back({static_cast<int>(cam), id, window});
        req->slots.push_back({f.id, cam, static_cast<int>(k)});
      }
    }
  }
}

void FaceTracker::prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* req) {
  *req = TrackRequest{};
  kernel_ = &kernel;
  // No model yet, or re-acquisition has failed for a while: try to build a (new) model.
  // The old one keeps being searched for until a new one exists, so a driver who looks
  // ahead again is found with the old rotation reference.
  const bool rebuild = has_model_ && state_ == TrackerState::kLost &&
                       lost_frames_ > options_.reacquire_frames;
  if (!has_model_ || rebuild) {
    FrameResult r;
    r.frame = frame.index;
    r.time_s = frame.time_s;
    r.state = state_;
    if (try_initialise(frame, kernel)) {
      const Pose p = model_.initial_pose();
      r.success = true;
      r.confidence = 1;
      r.translation_mm = p.t;
      r.n_features = r.n_inliers = static_cast<int>(model_.features.size());
      r.state = TrackerState::kTracking;
      r.model_created = true;
      req->ready = r;
      req->has_ready = true;
      return;
    }
    if (!has_model_) {
      req->ready = r;
      req->has_ready = true;
      return;
    }
  }
  // While lost, search with wider windows around the last good pose and, on alternate
  // frames, around the model-creation pose: drivers return to look ahead from about where
  // they sat, and finding the old model there keeps the rotation reference.
  req->reacquire = state_ == TrackerState::kLost;
  if (!req->reacquire) req->predicted = predict(frame.index);
  else req->predicted = lost_frames_ % 2 == 1 ? model_.initial_pose() : history_.back().second;
  add_jobs(req->predicted, options_.search_radius_px * (req->reacquire ? 3 : 1), kernel, req);
}

FrameResult FaceTracker::finish(const StereoFrame& frame, const TrackRequest& req,
                                std::span<const NccResult> results) {
  ++stats_.frames;
  if (req.has_ready) {
    stats_.frames_with_pose += req.ready.success;
    return req.ready;
  }
  FrameResult out;
  out.frame = frame.index;
  out.time_s = frame.time_s;

  // eq. 5.7: per feature and camera, the cluster texture that correlates best; accepted
  // when every size clears h_tc (eq. 4.9 with the tracking threshold, §5.1).
  struct Best {
    float score = -1e9f;
    const NccResult* result = nullptr;
  };
  std::vector<Best> best(2 * (model_.features.empty() ? 0 : model_.features.back().id + 1));
  for (size_t i = 0; i < req.slots.size() && i < results.size(); ++i) {
    const NccResult& r = results[i];
    if (!r.valid) continue;
    Best& b = best[2 * req.slots[i].feature_id + static_cast<int>(req.slots[i].camera)];
    if (r.score > b.score) b = {r.score, &r};
  }
  CameraObservations obs[2];
  for (int c = 0; c < 2; ++c) obs[c].focal_px = focal_px(intrinsics(rig_, static_cast<Camera>(c)));
  std::vector<cv::Point2d> pixels[2];
  std::vector<char> tracked(model_.features.empty() ? 0 : model_.features.back().id + 1, 0);
  for (const Feature& f : model_.features) {
    for (int c = 0; c < 2; ++c) {
      const Best& b = best[2 * f.id + c];
      if (!b.result) continue;
      bool ok = true;
      for (int k = 0; k < b.result->n_sizes; ++k)
        ok &= b.result->size_scores[k] > options_.track_threshold;
      if (!ok) continue;
      obs[c].model_points.emplace_back(f.position[0], f.position[1], f.position[2]);
      pixels[c].emplace_back(b.result->subpixel.x, b.result->subpixel.y);
      tracked[f.id] = 1;
    }
  }
  for (int c = 0; c < 2; ++c)
    obs[c].normalized_points = normalize_points(pixels[c], intrinsics(rig_, static_cast<Camera>(c)));
  out.n_features = static_cast<int>(std::count(tracked.begin(), tracked.end(), 1));

  const StereoPoseResult pose =
      estimate_stereo_pose(rig_, obs[0], obs[1], options_.pose, rng_, &req.predicted);
  const bool plausible =
      pose.success && rotation_angle_deg(pose.right_from_model.R, req.predicted.R) <=
                          options_.max_rotation_jump_deg;
  if (plausible && pose.num_inliers >= options_.min_inliers) {
    out.success = true;
    out.rotation = ypr_from_rotation(pose.right_from_model.R);
    out.translation_mm = pose.right_from_model.t;
    out.n_inliers = pose.num_inliers;
    out.reproj_px = pose.mean_reproj_px;
    out.confidence = pose.confidence;
    out.state = TrackerState::kTracking;
    if (state_ == TrackerState::kLost) ++stats_.reacquired;
    state_ = TrackerState::kTracking;
    lost_frames_ = 0;
    history_.emplace_back(frame.index, pose.right_from_model);
    if (history_.size() > 2) history_.erase(history_.begin());
    ++stats_.frames_with_pose;
    if (kernel_ && pose.confidence >= options_.reregister_min_confidence)
      reregister(frame, *kernel_, pose.right_from_model);
  } else {
    if (state_ == TrackerState::kTracking) ++stats_.losses;
    state_ = TrackerState::kLost;
    ++lost_frames_;
    out.n_inliers = pose.num_inliers;
    out.state = TrackerState::kLost;
  }
  return out;
}

}  // namespace gazeflow
