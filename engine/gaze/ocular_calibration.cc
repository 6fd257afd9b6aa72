// Ocular radius and rest offset from fixations on salient zones (§6.1.5).
#include "engine/gaze/ocular_calibration.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {
namespace {
constexpr double kDeg = M_PI / 180.0;
// Residual scale of one fixation (deg): a driver looks within a few degrees of a zone's
// centre. The priors are expressed in fixations of this spread.
constexpr double kFixationSdDeg = 3.0;
constexpr int kFramesPerFixation = 10;  // a fixation is subsampled to this many frames

double angle_deg(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::atan2(cv::norm(a.cross(b)), a.dot(b)) / kDeg;
}

// Eye yaw/pitch (deg) of a camera-frame direction in the head frame of rotation R.
void head_angles(const cv::Vec3d& dir, const cv::Matx33d& R, double* yaw, double* pitch) {
  eye_angles_from_direction(R.t() * dir, yaw, pitch);
}

template <class F>
double golden_min(F f, double a, double b) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 40 && b - a > 1e-3; ++it) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
    }
  }
  return (a + b) / 2;
}
}  // namespace

Status OcularCalibrationOptions::Check() const {
  if (!(min_mm > 0 && min_mm < max_mm) || !(prior_mm >= min_mm && prior_mm <= max_mm))
    return Status::Error("ocular radius: need 0 < min_mm <= prior_mm <= max_mm");
  if (!(prior_weight >= 0) || !(prior_sd_mm > 0) || !(offset_prior_sd_deg > 0) ||
      !(max_offset_deg >= 0) || max_fixations < 1 || !(gain_prior_sd > 0) ||
      !(min_gain > 0 && min_gain <= 1 && max_gain >= 1))
    return Status::Error("ocular radius: priors and bounds out of range");
  if (min_fixation_frames < 2 || !(fixation_max_step_deg > 0) || !(min_eye_angle_deg >= 0) ||
      !(max_residual_fraction > 0) || !(converged_se_mm > 0) || min_samples < 2)
    return Status::Error("ocular radius: fixation and convergence settings out of range");
  return Status::Ok();
}

cv::Vec3d mean_eye_direction(const std::vector<EyeRay>& rays, double r) {
  cv::Vec3d s(0, 0, 0);
  for (const EyeRay& e : rays) s += eye_direction(e, r);
  const double n = cv::norm(s);
  return n > 0 ? s / n : s;
}

cv::Vec3d offset_direction(const cv::Vec3d& dir, const cv::Matx33d& R, double dy, double dp,
                           double gain) {
  if (dy == 0 && dp == 0 && gain == 1) return dir;
  double y, p;
  head_angles(dir, R, &y, &p);
  return R * eye_direction_in_head(y + dy, gain * p + dp);
}

OcularCalibration::OcularCalibration(OcularCalibrationOptions options)
    : o_(std::move(options)), radius_(o_.prior_mm) {}

void OcularCalibration::reset() {
  radius_ = o_.prior_mm;
  offset_[0] = offset_[1] = 0;
  gain_ = 1;
  converged_ = false;
  samples_.clear();
  fixations_.clear();
  fix_zone_ = -1;
  fix_rays_.clear();
  fix_origins_.clear();
  fix_R_.clear();
}

cv::Vec3d OcularCalibration::direction(const std::vector<EyeRay>& rays, const cv::Matx33d& R) const {
  return offset_direction(mean_eye_direction(rays, radius_), R, offset_[0], offset_[1], gain_);
}

bool OcularCalibration::salient(const std::string& name) const {
  return o_.salient_zones.empty() ||
         std::find(o_.salient_zones.begin(), o_.salient_zones.end(), name) !=
             o_.salient_zones.end();
}

void OcularCalibration::add_frame(const std::vector<EyeRay>& rays, const cv::Matx33d& R,
                                  const std::vector<Zone>& zones, int zone,
                                  const cv::Vec3d& origin) {
  const bool usable = !rays.empty() && zone >= 0 && zone < static_cast<int>(zones.size()) &&
                      salient(zones[zone].name);
  const cv::Vec3d dir = usable ? direction(rays, R) : cv::Vec3d(0, 0, 0);
  const bool continues = usable && zone == fix_zone_ && !fix_rays_.empty() &&
                         angle_deg(dir, last_dir_) <= o_.fixation_max_step_deg;
  if (!continues) {
    close_fixation(zones);
    if (usable) fix_zone_ = zone;
  }
  if (usable) {
    fix_rays_.push_back(rays);
    fix_origins_.push_back(origin);
    fix_R_.push_back(R);
    last_dir_ = dir;
  }
}

void OcularCalibration::close_fixation(const std::vector<Zone>& zones) {
  const int n = static_cast<int>(fix_rays_.size());
  const int z = fix_zone_;
  fix_zone_ = -1;
  Fixation f;
  if (n >= o_.min_fixation_frames && z >= 0) {
    const int step = std::max(1, n / kFramesPerFixation);
    double res2 = 0;
    for (int i = 0; i < n; i += step) {
      cv::Vec3d t = zones[z].center - fix_origins_[i];
      t /= cv::norm(t);
      cv::Vec3d rest(0, 0, 0);
      for (const EyeRay& e : fix_rays_[i]) rest += e.v0;
      f.eye_angle = std::max(f.eye_angle, angle_deg(rest, t));
      const double a = angle_deg(direction(fix_rays_[i], fix_R_[i]), t);
      res2 += a * a;
      f.rays.push_back(fix_rays_[i]);
      f.target.push_back(t);
      f.R.push_back(fix_R_[i]);
    }
    // A fixation far from the zone's centre at the current estimate looked at something else.
    if (std::sqrt(res2 / f.target.size()) > o_.max_residual_fraction * zones[z].radius_deg)
      f.target.clear();
  }
  fix_rays_.clear();
  fix_origins_.clear();
  fix_R_.clear();
  if (f.target.empty()) return;
  fixations_.push_back(std::move(f));
  if (static_cast<int>(fixations_.size()) > o_.max_fixations) fixations_.erase(fixations_.begin());
  solve();
}

void OcularCalibration::solve() {
  const double s2 = kFixationSdDeg * kFixationSdDeg;
  const double w_off = o_.prior_weight * s2 / (o_.offset_prior_sd_deg * o_.offset_prior_sd_deg);
  const double w_gain = o_.prior_weight * s2 / (o_.gain_prior_sd * o_.gain_prior_sd);
  // For a radius, in closed form: the yaw offset (the fixations' mean yaw residual) and the
  // pitch gain and offset (least squares of true on measured pitch), each fixation weighing
  // one and the priors shrinking towards offset 0, gain 1.
  struct Map { double dy = 0, dp = 0, g = 1; };
  auto map_for = [&](double r) {
    double sy = 0, a00 = w_gain, a01 = 0, a11 = w_off, b0 = w_gain, b1 = 0;
    for (const Fixation& f : fixations_) {
      const double w = 1.0 / f.target.size();
      for (size_t i = 0; i < f.target.size(); ++i) {
        double my, mp, ty, tp;
        head_angles(mean_eye_direction(f.rays[i], r), f.R[i], &my, &mp);
        head_angles(f.target[i], f.R[i], &ty, &tp);
        sy += w * (ty - my);
        a00 += w * mp * mp, a01 += w * mp, a11 += w, b0 += w * mp * tp, b1 += w * tp;
      }
    }
    Map m;
    m.dy = std::clamp(sy / (fixations_.size() + w_off), -o_.max_offset_deg, o_.max_offset_deg);
    const double det = a00 * a11 - a01 * a01;
    if (det > 1e-9) {
      m.g = std::clamp((b0 * a11 - a01 * b1) / det, o_.min_gain, o_.max_gain);
      m.dp = std::clamp((b1 - a01 * m.g) / a11, -o_.max_offset_deg, o_.max_offset_deg);
    }
    return m;
  };
  auto cost_of = [&](const std::vector<const Fixation*>& fs, double r, const Map& m) {
    double c = 0;
    for (const Fixation* f : fs) {
      double cf = 0;
      for (size_t i = 0; i < f->target.size(); ++i) {
        const double a = angle_deg(
            offset_direction(mean_eye_direction(f->rays[i], r), f->R[i], m.dy, m.dp, m.g),
            f->target[i]);
        cf += a * a;
      }
      c += cf / f->target.size();
    }
    return c;
  };
  std::vector<const Fixation*> all;
  for (const Fixation& f : fixations_) all.push_back(&f);
  const double w_r = o_.prior_weight * s2 / (o_.prior_sd_mm * o_.prior_sd_mm);
  auto total = [&](double r) {
    const Map m = map_for(r);
    const double d = r - o_.prior_mm;
    return cost_of(all, r, m) + w_r * d * d + w_off * (m.dy * m.dy + m.dp * m.dp) +
           w_gain * (m.g - 1) * (m.g - 1);
  };
  // The inner closed forms make the cost lumpy in r: a coarse grid, then golden section.
  double best_r = o_.prior_mm, best_c = total(best_r);
  for (double r = o_.min_mm; r <= o_.max_mm; r += 0.25)
    if (const double c = total(r); c < best_c) best_c = c, best_r = r;
  radius_ = golden_min(total, std::max(o_.min_mm, best_r - 0.25), std::min(o_.max_mm, best_r + 0.25));
  const Map m = map_for(radius_);
  offset_[0] = m.dy, offset_[1] = m.dp, gain_ = m.g;
  // Convergence: each informative fixation's own best radius (at the joint mapping) must agree.
  samples_.clear();
  for (const Fixation& f : fixations_) {
    if (f.eye_angle < o_.min_eye_angle_deg) continue;
    const std::vector<const Fixation*> one{&f};
    samples_.push_back(golden_min([&](double r) { return cost_of(one, r, m); }, o_.min_mm,
                                  o_.max_mm));
  }
  if (static_cast<int>(samples_.size()) >= o_.min_samples) {
    double mean = 0, var = 0;
    for (double s : samples_) mean += s / samples_.size();
    for (double s : samples_) var += (s - mean) * (s - mean) / (samples_.size() - 1);
    converged_ = std::sqrt(var / samples_.size()) < o_.converged_se_mm;
  }
}

}  // namespace gazeflow
