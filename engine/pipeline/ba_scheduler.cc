// Keyframes, BA jobs and their application to the model (§5.4.2).
#include "engine/pipeline/ba_scheduler.h"

#include <algorithm>
#include <chrono>
#include <set>
#include <tuple>

#include "engine/geometry/rotation.h"

namespace gazeflow {

// One solver run on a snapshot of the model.
class BaScheduler::Job final : public BackgroundJob {
 public:
  Job(std::shared_ptr<BundleAdjuster> solver, BaProblem problem, int apply_frame)
      : solver_(std::move(solver)), problem_(std::move(problem)), apply_frame_(apply_frame) {}

  int apply_frame() const { return apply_frame_; }
  const BaProblem& problem() const { return problem_; }
  const BaResult& result() const { return result_; }
  const Status& status() const { return status_; }
  double solve_ms() const { return solve_ms_; }

 protected:
  void execute() override {
    const auto t0 = std::chrono::steady_clock::now();
    status_ = solver_->solve(problem_, &result_);
    solve_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  std::shared_ptr<BundleAdjuster> solver_;
  BaProblem problem_;
  int apply_frame_;
  BaResult result_;
  Status status_;
  double solve_ms_ = 0;
};

Status BaScheduleOptions::Check() const {
  auto fail = [](const char* what) { return Status::Error(std::string("bundle adjustment: ") + what); };
  if (!(keyframe_min_rotation_deg > 0)) return fail("keyframe_min_rotation_deg must be > 0");
  if (keyframe_min_inliers < 0) return fail("keyframe_min_inliers must be >= 0");
  if (!(keyframe_max_reproj_px > 0)) return fail("keyframe_max_reproj_px must be > 0");
  if (max_keyframes < 2) return fail("max_keyframes must be >= 2");
  if (apply_after_frames < 1) return fail("apply_after_frames must be >= 1");
  if (!(stop_correction_mm >= 0)) return fail("stop_correction_mm must be >= 0");
  if (quiet_runs_to_stop < 1) return fail("quiet_runs_to_stop must be >= 1");
  if (!(outlier_px > 0)) return fail("outlier_px must be > 0");
  return solver.Check();
}

Status BaScheduler::Create(const StereoRig& rig, const BaScheduleOptions& options,
                           std::unique_ptr<BaScheduler>* out) {
  if (Status s = options.Check(); !s.ok()) return s;
  std::unique_ptr<BundleAdjuster> solver;
  if (Status s = make_ceres_bundle_adjuster(options.solver, &solver); !s.ok()) return s;
  out->reset(new BaScheduler(rig, options, std::shared_ptr<BundleAdjuster>(std::move(solver))));
  return Status::Ok();
}

BaScheduler::BaScheduler(const StereoRig& rig, const BaScheduleOptions& options,
                         std::shared_ptr<BundleAdjuster> solver)
    : rig_(rig), options_(options), solver_(std::move(solver)) {}

BaScheduler::~BaScheduler() = default;

void BaScheduler::reset() {
  pending_.reset();
  handed_over_.reset();
  dirty_ = false;
  quiet_runs_ = 0;
  stats_ = BaStats{};
}

void BaScheduler::after_frame(int frame, const TrackedFeatures& tracked,
                              const StereoPoseResult& pose, int extension_keyframe,
                              FaceModel* model) {
  if (!options_.enabled) return;
  Keyframe* key = nullptr;
  if (extension_keyframe >= 0) {
    for (Keyframe& k : model->keyframes)
      if (k.id == extension_keyframe) key = &k;
    stats_.stopped = false;  // new points: the model changes again
    quiet_runs_ = 0;
  } else if (!stats_.stopped && pose.num_inliers >= options_.keyframe_min_inliers &&
             pose.mean_reproj_px <= options_.keyframe_max_reproj_px &&
             static_cast<int>(model->keyframes.size()) < options_.max_keyframes) {
    bool new_view = true;
    for (const Keyframe& k : model->keyframes)
      new_view &= rotation_angle_deg(k.right_from_model.R, pose.right_from_model.R) >=
                  options_.keyframe_min_rotation_deg;
    if (new_view) {
      Keyframe k;
      k.frame = frame;
      k.right_from_model = pose.right_from_model;
      model->add_keyframe(std::move(k));
      key = &model->keyframes.back();
    }
  }
  if (key) {
    // The tracked inliers of this frame (eq. 5.20's x_{i,t_k}^{r,l}).
    std::set<std::pair<int, int>> have;
    for (const Observation& o : key->observations) have.insert({o.feature_id, static_cast<int>(o.camera)});
    const bool used[2] = {pose.used_right, pose.used_left};
    const std::vector<char>* masks[2] = {&pose.right.inlier_mask, &pose.left.inlier_mask};
    for (int c = 0; c < 2; ++c) {
      if (!used[c]) continue;
      for (size_t i = 0; i < tracked.feature_ids[c].size() && i < masks[c]->size(); ++i) {
        if (!(*masks[c])[i] || !have.insert({tracked.feature_ids[c][i], c}).second) continue;
        key->observations.push_back(
            {tracked.feature_ids[c][i], static_cast<Camera>(c), tracked.pixels[c][i]});
      }
    }
    dirty_ = true;
  }
  if (dirty_ && !pending_ && !stats_.stopped) submit(frame, *model);
  stats_.keyframes = static_cast<int>(model->keyframes.size());
}

void BaScheduler::submit(int frame, const FaceModel& model) {
  BaProblem p;
  p.rig = rig_;
  std::set<int> ids;
  for (const Feature& f : model.features) {
    p.points.push_back({f.id, f.position,
                        options_.fix_creation_points &&
                            f.provenance.origin == FeatureOrigin::kInitialModel});
    ids.insert(f.id);
  }
  for (size_t k = 0; k < model.keyframes.size(); ++k) {
    const Keyframe& key = model.keyframes[k];
    // The creation keyframe fixes the gauge: the rotation reference cannot move.
    p.keyframes.push_back({key.id, key.right_from_model, k == 0});
    for (const Observation& o : key.observations)
      if (ids.count(o.feature_id)) p.observations.push_back({o.feature_id, key.id, o.camera, o.pixel});
  }
  pending_ = std::make_shared<Job>(solver_, std::move(p), frame + options_.apply_after_frames);
  handed_over_ = pending_;
  dirty_ = false;
}

std::shared_ptr<BackgroundJob> BaScheduler::take_job() { return std::move(handed_over_); }

Status BaScheduler::apply_due(int frame, FaceModel* model, bool* applied) {
  *applied = false;
  if (!pending_) return Status::Ok();
  if (options_.apply_when_ready ? !pending_->done() : frame < pending_->apply_frame())
    return Status::Ok();
  pending_->wait();  // offline: runs it here if no graph node has
  const std::shared_ptr<Job> job = std::move(pending_);
  handed_over_.reset();
  if (!job->status().ok()) return Status::Error("bundle adjustment: " + job->status().message());
  if (job->result().termination == BaTermination::kFailed) return Status::Ok();  // keep the model
  apply(*job, model);
  *applied = true;
  return Status::Ok();
}

void BaScheduler::apply(const Job& job, FaceModel* model) {
  const BaResult& r = job.result();
  for (size_t i = 0; i < r.points.size(); ++i) {
    if (!r.point_optimised[i]) continue;
    Feature* f = model->find_feature(r.points[i].id);
    if (!f) continue;  // dropped meanwhile
    f->position = r.points[i].X_model;
    f->azimuth_deg = model->azimuth_deg(f->position);
    f->limits = model->occlusion_limits(f->position);
  }
  for (size_t k = 0; k < r.keyframes.size(); ++k) {
    if (!r.keyframe_optimised[k]) continue;
    for (Keyframe& key : model->keyframes)
      if (key.id == r.keyframes[k].id) key.right_from_model = r.keyframes[k].right_from_model;
  }
  // Mismatched observations would keep pulling the next runs: they leave their keyframe.
  std::set<std::tuple<int, int, int>> outliers;  // keyframe, feature, camera
  const std::vector<BaObservation>& obs = job.problem().observations;
  for (size_t j = 0; j < obs.size(); ++j)
    if (r.observation_used[j] && r.residual_px[j] > options_.outlier_px)
      outliers.insert({obs[j].keyframe_id, obs[j].point_id, static_cast<int>(obs[j].camera)});
  if (!outliers.empty())
    for (Keyframe& key : model->keyframes)
      std::erase_if(key.observations, [&](const Observation& o) {
        return outliers.count({key.id, o.feature_id, static_cast<int>(o.camera)}) > 0;
      });

  ++stats_.runs;
  stats_.solve_ms += job.solve_ms();
  stats_.last_rms_px = r.final_rms_px;
  stats_.last_correction_mm = r.max_point_correction_mm;
  quiet_runs_ = r.max_point_correction_mm < options_.stop_correction_mm ? quiet_runs_ + 1 : 0;
  if (quiet_runs_ >= options_.quiet_runs_to_stop) stats_.stopped = true;
}

}  // namespace gazeflow
