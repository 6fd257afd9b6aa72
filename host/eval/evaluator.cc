// Frame matching and the scoring loop of `gazeflow eval`; file reading and eval.json.
#include "host/eval/evaluator.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "engine/geometry/rotation.h"
#include "host/eval/distraction_metrics.h"
#include "host/eval/eval_output.h"
#include "host/eval/event_metrics.h"
#include "host/eval/fatigue_metrics.h"
#include "host/eval/gaze_metrics.h"
#include "host/eval/rotation_metrics.h"
#include "host/eval/run_output_check.h"
#include "host/eval/translation_metrics.h"
#include "host/eval/zone_metrics.h"
#include "host/io/atomic_file.h"
#include "host/io/json.h"

namespace gazeflow {
namespace {

template <class Row>
Status index_by_frame(const std::vector<Row>& rows, const std::string& source,
                      std::map<int, const Row*>* out) {
  for (const auto& r : rows)
    if (!out->emplace(r.frame, &r).second)
      return Status::Error(source + ": frame " + std::to_string(r.frame) + " appears twice");
  return Status::Ok();
}

// Mean of the eyes the estimate reports; NaN when neither is known.
double estimated_eye_open(const PoseRow& p) {
  const bool r = !std::isnan(p.eye_open_right), l = !std::isnan(p.eye_open_left);
  if (r && l) return 0.5 * (p.eye_open_right + p.eye_open_left);
  if (r) return p.eye_open_right;
  if (l) return p.eye_open_left;
  return std::nan("");
}

bool finite3(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

// The estimate has a gaze on this row: what the pipeline's GazeSample calls valid.
bool has_gaze(const PoseRow& p) {
  return p.success && finite3(p.gaze_d[0], p.gaze_d[1], p.gaze_d[2]);
}

}  // namespace

Status EvalOptions::Check() const {
  if (!(lost_geodesic_deg > 0)) return Status::Error("lost_geodesic_deg must be > 0");
  if (!(blink_eye_open_below > 0 && blink_eye_open_below <= 1))
    return Status::Error("blink_eye_open_below must be in (0, 1]");
  if (blink_match_tolerance_frames < 0)
    return Status::Error("blink_match_tolerance_frames must be >= 0");
  if (!(min_excursion_deg > 0) || !(frontal_deg > 0))
    return Status::Error("min_excursion_deg and frontal_deg must be > 0");
  if (!(eyes_open_at_least >= 0 && eyes_open_at_least <= 1))
    return Status::Error("eyes_open_at_least must be in [0, 1]");
  if (!(event_match_tolerance_s >= 0))
    return Status::Error("event_match_tolerance_s must be >= 0");
  if (!(perclos_window_s > 0 && std::isfinite(perclos_window_s)))
    return Status::Error("perclos_window_s must be > 0");
  if (!(fatigue_onset_tolerance_s >= 0) || !(fatigue_duration_tolerance >= 0))
    return Status::Error("fatigue_onset_tolerance_s and fatigue_duration_tolerance must be >= 0");
  return Status::Ok();
}

Status evaluate_rows(const std::vector<TruthRow>& truth, const std::vector<PoseRow>& poses,
                     int init_frame, const EvalOptions& options, EvalReport* report,
                     const EvalSources& sources, std::vector<EvalFrame>* frames) {
  if (Status s = options.Check(); !s.ok()) return Status::Error("eval options: " + s.message());
  std::map<int, const TruthRow*> truth_at;
  std::map<int, const PoseRow*> pose_at;
  Status s;
  if (!(s = index_by_frame(truth, sources.truth, &truth_at))) return s;
  if (!(s = index_by_frame(poses, sources.poses, &pose_at))) return s;

  EvalReport r;
  r.init_frame = init_frame < 0 ? -1 : init_frame;
  r.truth_frames = static_cast<int>(truth.size());
  r.pose_frames = static_cast<int>(poses.size());
  for (const auto& [f, p] : pose_at) {
    if (truth_at.count(f)) ++r.matched_frames;
    else ++r.poses_without_truth;
  }
  r.truth_without_pose = r.truth_frames - r.matched_frames;

  const bool have_model = r.init_frame >= 0;
  cv::Matx33d R_init = cv::Matx33d::eye();
  if (have_model) {
    auto it = truth_at.find(r.init_frame);
    if (it == truth_at.end())
      return Status::Error(sources.summary + ": init_frame " + std::to_string(r.init_frame) +
                           " has no row in " + sources.truth);
    R_init = truth_rotation(*it->second);
  }

  if (frames) frames->clear();
  BinAccumulator yaw(thesis_yaw_bins()), pitch(thesis_pitch_bins()), roll(thesis_roll_bins());
  std::vector<double> geodesic, times, truth_open, est_open;
  std::vector<double> true_angle, frame_err;  // per frame after init: |R_gt_rel|, error or NaN
  std::vector<bool> lost;
  std::vector<std::string> truth_zone, est_zone;
  std::vector<bool> eyes_open;  // truth eye_open >= eyes_open_at_least
  std::vector<TranslationSample> translation;
  std::vector<GazeErrorSample> gaze_errors;
  std::vector<GazeSample> truth_samples, est_samples;  // the analytics' input
  ClosureSeries truth_closure, est_closure;            // lid closure per eye and combined
  // The truth timeline from model creation on (std::map iterates in frame order).
  for (auto it = truth_at.lower_bound(std::max(r.init_frame, 0)); it != truth_at.end(); ++it) {
    const TruthRow& t = *it->second;
    auto pit = pose_at.find(it->first);
    const PoseRow* p = pit == pose_at.end() ? nullptr : pit->second;
    ++r.frames_after_init;
    bool good = false;
    true_angle.push_back(have_model ? rotation_angle_deg(relative_rotation(truth_rotation(t), R_init),
                                                         cv::Matx33d::eye())
                                    : 0.0);
    frame_err.push_back(std::nan(""));
    EvalFrame ef;
    ef.frame = t.frame;
    ef.time_s = t.time_s;
    ef.truth_zone = t.zone;
    if (have_model) {
      const YawPitchRoll gt = ypr_from_rotation(relative_rotation(truth_rotation(t), R_init));
      ef.true_yaw_deg = gt.yaw_deg, ef.true_pitch_deg = gt.pitch_deg, ef.true_roll_deg = gt.roll_deg;
    }
    // A row claiming success without a full rotation is a failed frame, not a crash.
    if (have_model && p && p->success && finite3(p->yaw_deg, p->pitch_deg, p->roll_deg)) {
      ++r.success_frames;
      const cv::Matx33d R_gt = truth_rotation(t);
      const cv::Matx33d R_gt_rel = relative_rotation(R_gt, R_init);
      const YawPitchRoll gt = ypr_from_rotation(R_gt_rel);
      // Both sides go through the same decomposition, so an estimate written with another
      // but equivalent angle triple (e.g. |pitch| > 90) is compared like for like.
      const cv::Matx33d R_est = rotation_from_ypr({p->yaw_deg, p->pitch_deg, p->roll_deg});
      const YawPitchRoll est = ypr_from_rotation(R_est);
      const double err = rotation_angle_deg(R_est, R_gt_rel);
      geodesic.push_back(err);
      frame_err.back() = err;
      ef.err_deg = err;
      ef.est_yaw_deg = est.yaw_deg, ef.est_pitch_deg = est.pitch_deg, ef.est_roll_deg = est.roll_deg;
      yaw.add(gt.yaw_deg, est.yaw_deg);  // Table 7.1: each angle binned by its own range
      pitch.add(gt.pitch_deg, est.pitch_deg);
      roll.add(gt.roll_deg, est.roll_deg);
      good = err <= options.lost_geodesic_deg;
      if (finite3(p->tx_mm, p->ty_mm, p->tz_mm))
        translation.push_back({R_gt, {t.tx_mm, t.ty_mm, t.tz_mm}, {p->tx_mm, p->ty_mm, p->tz_mm}});
    }
    times.push_back(t.time_s);
    lost.push_back(!good);
    truth_open.push_back(t.eye_open);
    est_open.push_back(p ? estimated_eye_open(*p) : std::nan(""));
    truth_zone.push_back(t.zone);
    est_zone.push_back(p ? p->zone : std::string());
    eyes_open.push_back(t.eye_open >= options.eyes_open_at_least);
    // The gaze is absolute (right camera frame), so it is compared with the absolute truth.
    if (p && has_gaze(*p) && eyes_open.back() && !t.occluded) {
      const double err = direction_angle_deg({p->gaze_d[0], p->gaze_d[1], p->gaze_d[2]},
                                             true_gaze_direction(t));
      if (std::isfinite(err)) {
        gaze_errors.push_back({err, p->gaze_source, t.eye_pitch_deg});
        ef.gaze_err_deg = err;
      }
    }
    const double ef_true_yaw = ef.true_yaw_deg, ef_true_pitch = ef.true_pitch_deg;
    if (frames) frames->push_back(std::move(ef));
    // Both sides on the truth's clock, so their events compare in the same time base.
    // The truth: an ideal tracker that always sees the face, its angles relative to the
    // model-creation pose as the estimate's are.
    GazeSample ts{t.frame, t.time_s, true, t.zone, t.eye_open};
    ts.face = true;
    ts.closure = t.closure();
    ts.head_yaw_deg = have_model ? ef_true_yaw : t.yaw_deg;
    ts.head_pitch_deg = have_model ? ef_true_pitch : t.pitch_deg;
    ts.eye_yaw_deg = t.eye_yaw_deg, ts.eye_pitch_deg = t.eye_pitch_deg;
    truth_samples.push_back(ts);
    truth_closure.right.push_back(t.closure_right_or_open());
    truth_closure.left.push_back(t.closure_left_or_open());
    truth_closure.mean.push_back(ts.closure);
    // The estimate as gazeflow run feeds its own analytics: the face while a pose exists, the
    // eye angles only from pupils measured in the frame (gaze_source eyes).
    GazeSample e{t.frame, t.time_s, p && has_gaze(*p), "", est_open.back()};
    if (e.valid) e.zone = p->zone;
    const bool pose = have_model && p && p->success && finite3(p->yaw_deg, p->pitch_deg, p->roll_deg);
    e.face = pose;
    if (pose) {
      e.closure = p->closure;
      e.head_yaw_deg = p->yaw_deg, e.head_pitch_deg = p->pitch_deg;
      if (has_gaze(*p) && p->gaze_source == "eyes")
        e.eye_yaw_deg = p->eye_yaw_deg, e.eye_pitch_deg = p->eye_pitch_deg;
    }
    est_samples.push_back(e);
    est_closure.right.push_back(pose ? p->closure_right : std::nan(""));
    est_closure.left.push_back(pose ? p->closure_left : std::nan(""));
    est_closure.mean.push_back(e.closure);
  }
  if (r.frames_after_init > 0)
    r.success_rate = static_cast<double>(r.success_frames) / r.frames_after_init;
  r.yaw = yaw.result();
  r.pitch = pitch.result();
  r.roll = roll.result();
  r.geodesic_deg = summarize_errors(std::move(geodesic));
  r.translation = translation_errors(translation);
  r.loss = loss_and_recovery(times, lost);
  r.frontal_return = frontal_return(true_angle, frame_err, options);

  const bool truth_zones = std::any_of(truth.begin(), truth.end(),
                                       [](const TruthRow& t) { return !t.zone.empty(); });
  const bool est_zones = std::any_of(poses.begin(), poses.end(),
                                     [](const PoseRow& p) { return !p.zone.empty(); });
  if (truth_zones && est_zones) {
    r.zones = zone_confusion(truth_zone, est_zone, eyes_open);
    r.zones.available = true;
  }
  const bool est_gaze = std::any_of(poses.begin(), poses.end(), has_gaze);
  if (est_gaze) {
    r.gaze = gaze_scores(gaze_errors);
    r.gaze.available = true;
  }
  if (truth_zones && est_gaze) {
    if (Status d = distraction_scores(truth_samples, est_samples, options, &r.distraction); !d)
      return Status::Error(sources.truth + ": distraction analytics: " + d.message());
    r.distraction.available = true;
  }
  const bool est_eyes = std::any_of(poses.begin(), poses.end(), [](const PoseRow& p) {
    return !std::isnan(estimated_eye_open(p));
  });
  if (est_eyes) {
    r.blinks = blink_scores(truth_open, est_open, options);
    r.blinks.available = true;
    r.eye_open = eye_open_error(truth_open, est_open);
    r.eye_open.available = true;
  }
  const bool est_closure_any = std::any_of(poses.begin(), poses.end(), [](const PoseRow& p) {
    return p.success && (std::isfinite(p.closure) || std::isfinite(p.closure_right) ||
                         std::isfinite(p.closure_left));
  });
  if (have_model && est_closure_any) {
    if (Status f = fatigue_scores(truth_samples, est_samples, truth_closure, est_closure, options,
                                  &r.fatigue);
        !f)
      return Status::Error(sources.truth + ": fatigue analytics: " + f.message());
    r.fatigue.available = true;
  }
  *report = std::move(r);
  return Status::Ok();
}

Status score_run_output(const std::string& session_dir, const std::string& out_dir,
                        const EvalOptions& options, const std::vector<PoseRow>* poses_read,
                        EvalReport* report, std::vector<EvalFrame>* frames) {
  EvalSources src;
  src.truth = session_dir + "/truth.csv";
  src.poses = out_dir + "/poses.csv";
  src.summary = out_dir + "/summary.json";
  std::vector<TruthRow> truth;
  std::vector<PoseRow> own;
  RunOutputInfo run;
  Status s;
  // The summary first: an incomplete or stale OUT is refused before its rows are read.
  if (!(s = check_run_summary(session_dir, out_dir, &run))) return s;
  if (!(s = read_truth_csv(src.truth, &truth))) return s;
  if (!poses_read && !(s = read_poses_csv(src.poses, &own))) return s;
  const std::vector<PoseRow>& poses = poses_read ? *poses_read : own;
  if (!(s = check_pose_rows(out_dir, run, poses.size()))) return s;
  return evaluate_rows(truth, poses, run.init_frame, options, report, src, frames);
}

Status evaluate(const std::string& session_dir, const std::string& out_dir, EvalReport* report,
                const EvalOptions& options) {
  if (Status s = score_run_output(session_dir, out_dir, options, nullptr, report); !s.ok()) return s;
  return write_file_atomic(out_dir + "/eval.json", eval_report_json(*report));
}

}  // namespace gazeflow
