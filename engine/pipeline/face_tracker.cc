// The tracking loop of Fig. 5.1: prepare = state, prediction and the frame's NCC jobs; finish =
// correspondences, robust pose, plausibility, state transition and model updates.
#include "engine/pipeline/face_tracker.h"

#include <algorithm>
#include <cmath>

#include "engine/geometry/projection.h"
#include "engine/pipeline/detection_hypothesis.h"
#include "engine/pipeline/face_detector.h"
#include "engine/pose/stereo_pose.h"
#include "engine/track/reacquisition.h"
#include "engine/track/view_direction.h"

namespace gazeflow {

Status FaceTracker::Create(const StereoRig& rig, const TrackerOptions& options,
                           ProjectionKernel* projections, std::unique_ptr<FaceTracker>* out) {
  if (Status s = options.Check(); !s.ok()) return Status::Error("tracker options: " + s.message());
  std::unique_ptr<FaceTracker> t(new FaceTracker(rig, options));
  if (Status s = FaceDetector::Create(options.face_cascade, options.detect_downscale, &t->detector_);
      !s.ok())
    return s;
  if (Status s = BaScheduler::Create(rig, options.ba, &t->ba_); !s.ok()) return s;
  if (projections && options.gaze.enabled) {
    t->projections_ = projections;
    if (Status s = EyeStage::Create(rig, options.gaze, &t->eyes_); !s.ok()) return s;
  }
  *out = std::move(t);
  return Status::Ok();
}

FaceTracker::FaceTracker(const StereoRig& rig, const TrackerOptions& options)
    : rig_(rig),
      options_(options),
      rng_(options.seed),
      bank_(rig, options.textures),
      reregisterer_(rig, options.reregister, options.track_sizes().back()),
      extender_(rig, options.extension,
                {options.extension_stereo_sizes, options.stereo_threshold,
                 options.track_sizes().back()}),
      health_(rig, options.health),
      state_(options.state) {}

FaceTracker::~FaceTracker() = default;

TrackerStats FaceTracker::stats() const {
  const TrackingCounters& c = state_.counters();
  TrackerStats s;
  s.init_frame = c.init_frame;
  s.models_built = c.models_built;
  s.losses = c.losses;
  s.reacquired = c.reacquired;
  s.reacquired_at_detection = seeded_found_;
  s.frames = frames_;
  s.frames_with_pose = frames_with_pose_;
  s.last_init = last_init_;
  s.extensions = extender_.extensions();
  s.features = static_cast<int>(model_.features.size());
  s.demoted = health_.demoted_count();
  s.dropped = dropped_;
  s.evicted = evicted_;
  s.ba = ba_->stats();
  return s;
}

Status FaceTracker::release(NccKernel& kernel) {
  if (eyes_)
    if (Status s = eyes_->release(kernel); !s.ok()) return s;
  return bank_.release(kernel);
}

Status FaceTracker::try_initialise(const StereoFrame& frame, NccKernel& kernel, bool* built) {
  *built = false;
  FaceModel m;
  if (Status s = initialise_model(rig_, options_, *detector_, frame, kernel, rng_, &m, &last_init_);
      !s.ok())
    return s;
  if (last_init_ != InitOutcome::kOk) return Status::Ok();
  // The new model replaces the old one (and its atlas slots).
  if (Status s = bank_.load(m, kernel); !s.ok()) return s;
  model_ = std::move(m);
  // Chapter 6: the eyes are located on the frame the model was built from.
  if (eyes_)
    if (Status s = eyes_->init(frame, &model_, kernel, *projections_); !s.ok()) return s;
  extender_.reset(model_);
  reregisterer_.reset(model_);
  health_.reset();
  usage_.reset();
  ba_->reset();
  seeded_failures_ = 0;
  predictor_.reset(frame.index, model_.initial_pose());
  state_.model_built(frame.index);
  *built = true;
  return Status::Ok();
}

std::optional<Pose> FaceTracker::old_model_seed(const StereoFrame& frame, bool* face_seen) {
  *face_seen = true;
  const cv::Vec3d& d = model_.detected_face_offset;
  if (seeded_failures_ >= options_.state.old_model_tries ||
      !(std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2])))
    return std::nullopt;
  // The same detection initialise_model would run on this frame: without a face in both
  // cameras no model could be built from it either.
  const std::optional<FaceBoxes> boxes =
      detector_->detect_stereo(frame.right, frame.left, options_.face_widen_px);
  if (!boxes) {
    *face_seen = false;
    last_init_ = InitOutcome::kNoFace;
    return std::nullopt;
  }
  const std::optional<cv::Vec3d> p = detected_face_point(rig_, *boxes);
  if (!p) {
    ++seeded_failures_;  // a face, but no place for it: counts as a failed search
    return std::nullopt;
  }
  // The views in turn, one per detection (deterministic: by the count of failed searches).
  const std::vector<cv::Matx33d> views = detection_rotations(model_, options_.reacquisition);
  return detection_hypothesis(model_, views[static_cast<size_t>(seeded_failures_) % views.size()],
                              *p);
}

namespace {

// Job counts by kind and camera: the face's jobs come first in `jobs`, the eyes' after them.
void count_jobs(const TrackRequest& req, StageTimes* t) {
  for (size_t i = 0; i < req.jobs.size(); ++i) {
    const int kind = static_cast<int>(i < req.slots.size() ? NccJobKind::kFace : NccJobKind::kEye);
    ++t->ncc_jobs[kind][req.jobs[i].image];
  }
}

// Candidates evaluated per kind and camera (the windows as the kernel clipped them), and what
// the correspondence step looked at.
void count_results(const TrackRequest& req, std::span<const NccResult> results,
                   const TrackedFeatures& tracked, StageTimes* t) {
  for (size_t i = 0; i < results.size() && i < req.jobs.size(); ++i) {
    if (!results[i].valid) continue;
    const int kind = static_cast<int>(i < req.slots.size() ? NccJobKind::kFace : NccJobKind::kEye);
    t->ncc_candidates[kind][req.jobs[i].image] += results[i].window.area();
  }
  t->peaks_examined = static_cast<int>(std::min(req.slots.size(), results.size()));
  for (int c = 0; c < 2; ++c) t->features_tracked[c] = static_cast<int>(tracked.feature_ids[c].size());
}

}  // namespace

Status FaceTracker::add_jobs(const Pose& pose, int radius, NccKernel& kernel, TrackRequest* req) {
  const YawPitchRoll ypr = ypr_from_rotation(pose.R);
  const cv::Rect image(0, 0, rig_.image_width, rig_.image_height);
  for (const Feature& f : model_.features) {
    if (!f.visible(ypr)) continue;  // §4.2.1 self-occlusion
    const cv::Vec3d X = pose.apply(f.position);
    for (Camera cam : {Camera::kRight, Camera::kLeft}) {
      cv::Point2d px;
      if (!project(rig_, cam, X, &px)) continue;
      const cv::Rect window(cvRound(px.x) - radius, cvRound(px.y) - radius, 2 * radius + 1,
                            2 * radius + 1);
      if ((window & image).area() == 0) continue;
      // eq. 5.7 over the textures captured nearest to this view; finish() takes the best.
      for (int k : bank_.nearest(f, cam, pose)) {
        int id;
        if (Status s = bank_.warped_slot(f, k, cam, pose, kernel, &id); !s.ok()) return s;
        req->jobs.push_back({static_cast<int>(cam), id, window});
        req->slots.push_back({f.id, cam, k});
      }
    }
  }
  return Status::Ok();
}

Status FaceTracker::prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* req) {
  *req = TrackRequest{};
  // A few clock reads per stage and frame (docs/pipeline.md, "Cost per stage"); no decision
  // below reads them.
  StageClock clock(&req->times);
  // No model yet, or re-acquisition has failed for long: try to build a (new) model. The old
  // one keeps being searched for until a new one exists, so a driver who looks ahead again
  // is found with the old rotation reference: first where the detector sees the face, and
  // only when that fails options.state.old_model_tries times does a new model replace it.
  std::optional<Pose> seed;
  if (state_.wants_model()) {
    bool face_seen = true;
    if (state_.has_model()) {
      seed = old_model_seed(frame, &face_seen);
      clock.mark(PipelineStage::kDetect);
    }
    if (!seed && face_seen) {
      FrameResult r;
      r.frame = frame.index;
      r.time_s = frame.time_s;
      r.state = state_.state();
      bool built;
      if (Status s = try_initialise(frame, kernel, &built); !s.ok()) return s;
      clock.mark(PipelineStage::kInitialise);
      if (built) {
        const Pose p = model_.initial_pose();
        r.success = true;
        r.confidence = 1;
        r.translation_mm = p.t;
        r.n_features = r.n_inliers = static_cast<int>(model_.features.size());
        r.state = TrackerState::kTracking;
        r.model_created = true;
      }
      if (built || !state_.has_model()) {
        req->ready = r;
        req->has_ready = true;
        return Status::Ok();
      }
    }
  }
  // §5.4.2: a bundle adjustment due at this frame corrects the model before it is used.
  bool applied;
  if (Status s = ba_->apply_due(frame.index, &model_, &applied); !s.ok()) return s;
  clock.mark(PipelineStage::kBaApply);
  req->reacquire = state_.state() == TrackerState::kLost ||
                   state_.state() == TrackerState::kReacquiring;
  req->seeded = seed.has_value();
  req->predicted = seed ? *seed
                   : req->reacquire
                       ? reacquisition_hypothesis(model_, predictor_.last(), state_.lost_frames(),
                                                  state_.state() == TrackerState::kLost,
                                                  options_.reacquisition)
                       : predictor_.predict(frame.index);
  clock.mark(PipelineStage::kPrediction);
  const int radius =
      options_.search_radius_px * (req->reacquire ? options_.reacquire_radius_factor : 1);
  if (Status s = add_jobs(req->predicted, radius, kernel, req); !s.ok()) return s;
  clock.mark(PipelineStage::kWarp);
  if (eyes_) eyes_->add_jobs(req->predicted, radius, &req->jobs, &req->eye_slots);
  clock.mark(PipelineStage::kGaze);
  count_jobs(*req, &req->times);
  req->times.reacquire = req->reacquire;
  return Status::Ok();
}

Status FaceTracker::remove_feature(int id, NccKernel& kernel) {
  if (Status s = bank_.remove(id, kernel); !s.ok()) return s;
  model_.remove_feature(id);
  health_.forget(id);
  usage_.forget(id);
  const int ids[1] = {id};
  for (int k : extender_.forget(ids)) model_.remove_keyframe(k);
  return Status::Ok();
}

Status FaceTracker::update_model(const StereoFrame& frame, NccKernel& kernel,
                                 const StereoPoseResult& pose, StageClock* clock) {
  health_.update(model_, diagnostics_.tracked, pose.right_from_model);
  usage_.record(frame.index, diagnostics_.used, pose);
  for (int id : health_.to_drop()) {
    if (Status s = remove_feature(id, kernel); !s.ok()) return s;
    ++dropped_;
  }
  clock->mark(PipelineStage::kHealth);
  std::vector<int> grown;
  reregisterer_.update(frame, pose.right_from_model, predictor_.predict(frame.index + 1),
                       pose.confidence, &model_, &grown);
  for (int id : grown)
    if (Status s = bank_.sync(*model_.find_feature(id), kernel); !s.ok()) return s;
  clock->mark(PipelineStage::kReregister);
  // §5.4.1: too few features left in a camera -> new ones on the exposed side.
  const int inliers[2] = {pose.used_right ? pose.right.num_inliers : 0,
                          pose.used_left ? pose.left.num_inliers : 0};
  if (extender_.wants_extension(pose.right_from_model, inliers, pose.mean_reproj_px)) {
    if (Status s = extender_.extend(frame, pose.right_from_model, kernel, &model_,
                                    &diagnostics_.extension);
        !s.ok())
      return s;
    diagnostics_.extended = true;
    for (int id : diagnostics_.extension.new_ids)
      if (Status s = bank_.sync(*model_.find_feature(id), kernel); !s.ok()) return s;
  }
  clock->mark(PipelineStage::kExtension);
  ba_->after_frame(frame.index, diagnostics_.used, pose,
                   diagnostics_.extended ? diagnostics_.extension.keyframe : -1, &model_);
  clock->mark(PipelineStage::kBaSchedule);
  // The model's bound: the extension features most crowded by others leave (after
  // BA took this frame's observations, so that none of a removed feature stays behind).
  if (diagnostics_.extended) {
    const std::vector<int> out = usage_.over_budget(
        model_, options_.extension.max_features, [this](int id) { return health_.demoted(id); },
        diagnostics_.extension.new_ids);
    for (int id : out)
      if (Status s = remove_feature(id, kernel); !s.ok()) return s;
    evicted_ += static_cast<int>(out.size());
    clock->mark(PipelineStage::kExtension);
  }
  return Status::Ok();
}

void FaceTracker::camera_weights(const TrackedFeatures& used, const Pose& pose, double w[2]) const {
  for (int c = 0; c < 2; ++c) {
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < used.feature_ids[c].size(); ++i) {
      const Feature* f = model_.find_feature(used.feature_ids[c][i]);
      const int k = used.textures[c][i];
      if (!f || k < 0 || k >= static_cast<int>(f->cluster.size())) continue;
      const Texture& t = f->cluster[k];
      sum += angle_between_deg(view_direction(rig_, f->position, static_cast<Camera>(c), pose),
                               view_direction(rig_, f->position, t.camera, t.right_from_model));
      ++n;
    }
    const double m = n ? sum / n : 0;
    w[c] = 1 / (1 + std::pow(m / options_.view_weight_scale_deg, 2));
  }
  const double top = std::max(w[0], w[1]);
  for (int c = 0; c < 2; ++c) w[c] /= top;
}

Status FaceTracker::finish(const StereoFrame& frame, NccKernel& kernel, const TrackRequest& req,
                           std::span<const NccResult> results, FrameResult* result) {
  ++frames_;
  if (req.has_ready) {
    frames_with_pose_ += req.ready.success;
    *result = req.ready;
    result->times = req.times;
    return Status::Ok();
  }
  FrameResult out;
  out.times = req.times;
  StageClock clock(&out.times);
  out.frame = frame.index;
  out.time_s = frame.time_s;
  diagnostics_ = FrameDiagnostics{};
  diagnostics_.tracked =
      collect_tracked_features(rig_, model_, req.slots, results.first(req.slots.size()),
                               options_.track_threshold);
  out.n_features = diagnostics_.tracked.n_features;
  // Features whose residual history says they move against the skull stay out of the pose.
  diagnostics_.used = select_tracked_features(
      diagnostics_.tracked, [this](int id) { return !health_.demoted(id); });
  const TrackedFeatures& used = diagnostics_.used;
  count_results(req, results, diagnostics_.tracked, &out.times);
  clock.mark(PipelineStage::kPeaks);
  double weights[2] = {1, 1};
  if (options_.view_weight_scale_deg > 0) camera_weights(used, req.predicted, weights);
  diagnostics_.pose = estimate_stereo_pose(rig_, used.camera[0], used.camera[1], options_.pose,
                                           rng_, &req.predicted, weights);
  const StereoPoseResult& pose = diagnostics_.pose;
  out.times.ransac_iterations = {pose.right.ransac_iterations, pose.left.ransac_iterations};
  clock.mark(PipelineStage::kPose);
  const bool plausible =
      pose.success && rotation_angle_deg(pose.right_from_model.R, req.predicted.R) <=
                          options_.max_rotation_jump_deg;
  out.n_inliers = pose.num_inliers;
  if (plausible && pose.num_inliers >= options_.min_inliers) {
    out.success = true;
    out.rotation = ypr_from_rotation(pose.right_from_model.R);
    out.translation_mm = pose.right_from_model.t;
    out.reproj_px = pose.mean_reproj_px;
    out.confidence = pose.confidence;
    state_.pose_found();
    if (req.seeded) ++seeded_found_;
    seeded_failures_ = 0;
    predictor_.add(frame.index, pose.right_from_model);
    ++frames_with_pose_;
    clock.skip();  // the state and prediction bookkeeping above: no stage of its own
    if (Status s = update_model(frame, kernel, pose, &clock); !s.ok()) return s;
    if (eyes_)
      if (Status s = eyes_->measure(frame, pose.right_from_model, req.eye_slots,
                                    results.subspan(req.slots.size()), *projections_, &out.gaze);
          !s.ok())
        return s;
    clock.mark(PipelineStage::kGaze);
  } else {
    state_.pose_missed();
    if (req.seeded) ++seeded_failures_;
  }
  out.state = state_.state();
  *result = out;
  return Status::Ok();
}

}  // namespace gazeflow
