// Residual histories, demotion with hysteresis, drops.
#include "engine/track/feature_health.h"

#include <algorithm>
#include <cmath>

#include "engine/geometry/projection.h"

namespace gazeflow {

Status FeatureHealthOptions::Check() const {
  auto fail = [](const char* what) { return Status::Error(std::string("feature health: ") + what); };
  if (!(window_frames >= 1)) return fail("window_frames must be >= 1");
  if (min_frames < 1) return fail("min_frames must be >= 1");
  if (!(max_relative_residual > 0)) return fail("max_relative_residual must be > 0");
  if (!(outlier_px > 0)) return fail("outlier_px must be > 0");
  if (!(max_outlier_rate > 0 && max_outlier_rate <= 1)) return fail("max_outlier_rate must be in (0, 1]");
  if (!(deformable_factor > 0 && deformable_factor <= 1)) return fail("deformable_factor must be in (0, 1]");
  if (!(reinstate_fraction > 0 && reinstate_fraction < 1)) return fail("reinstate_fraction must be in (0, 1)");
  if (!(max_view_offset_deg > 0)) return fail("max_view_offset_deg must be > 0");
  if (drop_after_frames < 1) return fail("drop_after_frames must be >= 1");
  return Status::Ok();
}

FeatureHealth::FeatureHealth(const StereoRig& rig, const FeatureHealthOptions& options)
    : rig_(rig), options_(options) {}

void FeatureHealth::reset() { by_id_.clear(); }

FeatureHealth::History* FeatureHealth::history(int id) {
  if (id < 0) return nullptr;
  if (static_cast<size_t>(id) >= by_id_.size()) by_id_.resize(id + 1);
  return &by_id_[id];
}

void FeatureHealth::update(const FaceModel& model, const TrackedFeatures& tracked, const Pose& pose) {
  if (!options_.enabled) return;
  // Residual of every tracked observation at the pose; a feature's is its worse camera.
  const double yaw = ypr_from_rotation(pose.R).yaw_deg;
  struct Residual {
    int id, camera;
    cv::Vec2d r;
    bool operator<(const Residual& o) const { return id < o.id || (id == o.id && camera < o.camera); }
  };
  std::vector<Residual> residuals;
  std::vector<double> all;
  for (int c = 0; c < 2; ++c) {
    for (size_t i = 0; i < tracked.feature_ids[c].size(); ++i) {
      const Feature* f = model.find_feature(tracked.feature_ids[c][i]);
      cv::Point2d px;
      if (!f || !project(rig_, static_cast<Camera>(c), pose.apply(f->position), &px)) continue;
      const cv::Point2d d = tracked.pixels[c][i] - px;
      all.push_back(std::hypot(d.x, d.y));
      if (std::abs(yaw - f->azimuth_deg) <= options_.max_view_offset_deg)
        residuals.push_back({f->id, c, {d.x, d.y}});
    }
  }
  if (all.empty()) return;
  std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
  const double median = std::max(all[all.size() / 2], 0.1);  // 0.1 px: tracking's own floor
  std::sort(residuals.begin(), residuals.end());
  const double a = 1.0 / options_.window_frames;
  for (size_t k = 0; k < residuals.size();) {
    const int id = residuals[k].id;
    History* h = history(id);
    double worst = 0;
    bool seen[2] = {false, false};
    for (; k < residuals.size() && residuals[k].id == id; ++k) {
      const Residual& q = residuals[k];
      const cv::Vec2d rel = q.r / median;
      // Capped so that one gross mistrack does not dominate the history.
      const double n = cv::norm(rel);
      const cv::Vec2d capped = n > 10 ? rel * (10 / n) : rel;
      cv::Vec2d& o = h->offset[q.camera];
      o = h->frames == 0 ? capped : (1 - a) * o + a * capped;
      seen[q.camera] = true;
      worst = std::max(worst, cv::norm(q.r));
    }
    h->relative = 0;
    for (int c = 0; c < 2; ++c) h->relative = std::max(h->relative, cv::norm(h->offset[c]));
    const double out =
        worst > std::max(options_.outlier_px, options_.max_relative_residual * median) ? 1.0 : 0.0;
    h->outlier_rate = h->frames == 0 ? out : (1 - a) * h->outlier_rate + a * out;
    ++h->frames;
    if (h->demoted) ++h->demoted_frames;
    if (h->frames < options_.min_frames) continue;
    const Feature* f = model.find_feature(id);
    const double k_region = f && f->region == FeatureRegion::kDeformable ? options_.deformable_factor : 1.0;
    const double max_rel = options_.max_relative_residual * k_region;
    const double max_out = options_.max_outlier_rate * k_region;
    if (!h->demoted) {
      h->demoted = h->relative > max_rel || h->outlier_rate > max_out;
    } else {
      const double f_re = options_.reinstate_fraction;
      if (h->relative < max_rel * f_re && h->outlier_rate < max_out * f_re) {
        h->demoted = false;
        h->demoted_frames = 0;
      }
    }
  }
}

bool FeatureHealth::demoted(int id) const {
  return id >= 0 && static_cast<size_t>(id) < by_id_.size() && by_id_[id].demoted;
}

int FeatureHealth::demoted_count() const {
  return static_cast<int>(std::count_if(by_id_.begin(), by_id_.end(),
                                        [](const History& h) { return h.demoted; }));
}

std::vector<int> FeatureHealth::to_drop() const {
  std::vector<int> ids;
  for (size_t i = 0; i < by_id_.size(); ++i)
    if (by_id_[i].demoted && by_id_[i].demoted_frames >= options_.drop_after_frames)
      ids.push_back(static_cast<int>(i));
  return ids;
}

void FeatureHealth::forget(int id) {
  if (History* h = history(id)) *h = History{};
}

}  // namespace gazeflow
