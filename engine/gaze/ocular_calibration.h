// Online ocular calibration (§6.1.5): while the driver fixates salient zones of known
// position (mirrors, road centre, dashboard), the fixations say which ocular radius r points
// the measured pupils at the zones. The thesis estimates r alone, by a recursive mean; we
// estimate with it the eyes' rest offset (yaw, pitch): the pupil measured at model creation
// is where the eyes looked then, which is only roughly the face normal, and a corneal glint
// or lid shadow on the pupil shifts that reference by a pixel or two (2-5 deg). Both are
// re-solved at each new fixation over all fixations so far (bounded), with priors (r =
// 12 mm, offset 0) until enough fixations agree. No calibration step for the driver.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "engine/gaze/eye_geometry.h"
#include "engine/gaze/zones.h"

namespace gazeflow {

struct OcularCalibrationOptions {
  double prior_mm = 12.0;       // human eyeball radius (adult mean); used until converged
  double prior_weight = 3.0;    // the prior counts as this many fixations
  double prior_sd_mm = 1.5;     // its spread (the cost of a fixation is in deg^2 / frame)
  double offset_prior_sd_deg = 3.0;  // the rest offset's prior spread around 0
  double max_offset_deg = 8.0;  // the offset is clamped to this
  // Vertical gain: the lids cover the top or bottom of a pupil that looks up or down, so
  // its centre moves less than the eye turns; the gain scales the measured eye pitch.
  double gain_prior_sd = 0.2;
  double min_gain = 0.7, max_gain = 1.6;
  int max_fixations = 40;       // the oldest are forgotten beyond this
  double min_mm = 8.0, max_mm = 17.0;  // the radius searched (anatomical range, generous)
  // Zones whose fixations calibrate; empty = every zone.
  std::vector<std::string> salient_zones{"road_center", "mirror_left", "mirror_right",
                                         "dashboard"};
  int min_fixation_frames = 8;      // a fixation lasts at least this long (~0.27 s at 30 fps)
  double fixation_max_step_deg = 2.0;  // gaze change between frames inside a fixation
  // A fixation calibrates only when the eyes turn at least this far from rest to reach the
  // zone: near rest the pupil barely moves and r is undetermined.
  double min_eye_angle_deg = 10.0;
  // ... and when the gaze (at the current estimate) reaches the zone centre within this
  // fraction of the zone radius (else the driver looked at something else there).
  double max_residual_fraction = 1.0;
  // Standard error of the fixations' own radii below which the estimate counts as converged
  // (reported; the estimate keeps following the last max_fixations fixations).
  double converged_se_mm = 0.4;
  int min_samples = 10;          // fixations at least, before convergence is declared (the
                                 // prior then weighs less than a quarter)
  Status Check() const;
};

class OcularCalibration {
 public:
  explicit OcularCalibration(OcularCalibrationOptions options = {});

  // One frame of measured pupils (empty = no eye measured: ends a fixation). `zone` is the
  // zone the current gaze falls in (-1: none); `origin` the gaze origin, right camera frame.
  void add_frame(const std::vector<EyeRay>& rays, const cv::Matx33d& right_from_model,
                 const std::vector<Zone>& zones, int zone, const cv::Vec3d& origin);
  void reset();

  double radius_mm() const { return radius_; }
  // Rest offset, degrees, added to the eye yaw/pitch measured from rest, and the gain on the
  // measured pitch.
  double offset_yaw_deg() const { return offset_[0]; }
  double offset_pitch_deg() const { return offset_[1]; }
  double pitch_gain() const { return gain_; }
  // The calibrated eye direction (right camera frame) of pupil observations at head
  // rotation R (right_from_model).
  cv::Vec3d direction(const std::vector<EyeRay>& rays, const cv::Matx33d& R) const;
  bool converged() const { return converged_; }
  int samples() const { return static_cast<int>(samples_.size()); }

 private:
  void close_fixation(const std::vector<Zone>& zones);
  void solve();
  struct Fixation {
    std::vector<std::vector<EyeRay>> rays;  // a few frames of it
    std::vector<cv::Vec3d> target;          // unit direction to the zone centre, per frame
    std::vector<cv::Matx33d> R;             // head rotation per frame
    double eye_angle = 0;                   // how far the eyes turned to reach it
  };
  bool salient(const std::string& name) const;

  OcularCalibrationOptions o_;
  double radius_;
  bool converged_ = false;
  std::vector<double> samples_;
  std::vector<Fixation> fixations_;
  double offset_[2] = {0, 0};
  double gain_ = 1;
  // The fixation being collected.
  int fix_zone_ = -1;
  std::vector<std::vector<EyeRay>> fix_rays_;
  std::vector<cv::Vec3d> fix_origins_;
  std::vector<cv::Matx33d> fix_R_;
  cv::Vec3d last_dir_{0, 0, 0};
};

// Mean unit gaze direction of several pupil observations for radius r (both eyes, both
// cameras: the cyclopean direction); offset_direction turns one by the rest offset (deg)
// and the pitch gain in the head frame of rotation R: (yaw + dy, gain * pitch + dp).
cv::Vec3d mean_eye_direction(const std::vector<EyeRay>& rays, double radius_mm);
cv::Vec3d offset_direction(const cv::Vec3d& dir, const cv::Matx33d& R, double yaw_deg,
                           double pitch_deg, double pitch_gain = 1.0);

}  // namespace gazeflow
