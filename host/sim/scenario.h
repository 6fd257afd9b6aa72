// Scenarios: seeded, smooth time lines of head pose, eye rotation, eyelids, facial
// expressions, occluding hands and illumination. Every scenario opens with ~1 s of the
// neutral frontal face looking at the right camera (yaw = pitch = roll = 0), when a tracker
// builds its model (§4, FORMATS.md).
//   yaw_sweep     head yaw to +90, across to -90 and back (12 s)
//   pitch_roll    pitch down/up +-30, then roll +-30 (12 s)
//   driving       glances between road, mirrors, dashboard, GPS, phone and tachograph with
//                 head-eye coordination, saccades, blinks, head translation, sunlight (30 s)
//   night         driving in very low light, headlight flashes, hands over the face,
//                 drowsy half-closed eyes (30 s)
//   fast          head turns up to 200 deg/s (10 s)
//   talking       driving (the same head, gaze and light for the same seed) on a phone call:
//                 talking spells (jaw at 3-6 syllables/s), smiles, raised brows (30 s)
//   pitch_wide    pitch down to +45 and up to -45, then the four corners of yaw +-60 with
//                 pitch +-30, back to frontal (15 s)
//   sweep_repeat  three yaw sweeps +90 / -90 / 0 with 2 s frontal holds between (30 s)
#pragma once
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/gaze/zones.h"
#include "engine/geometry/rotation.h"
#include "host/sim/expression.h"
#include "host/sim/motion.h"
#include "host/sim/sim_options.h"
#include "base/status.h"

namespace gazeflow {

// Everything that moves, at one instant.
struct SceneState {
  YawPitchRoll head;          // right_from_head, FORMATS.md convention
  cv::Vec3d head_t{0, 0, 0};  // head centre, right camera frame, mm
  double eye_yaw_deg = 0, eye_pitch_deg = 0;  // eye-in-head
  double eye_open = 1;
  bool hand = false;                       // a hand is in the scene
  cv::Matx33d hand_R = cv::Matx33d::eye();  // right_from_hand
  cv::Vec3d hand_t{0, 0, 0};
  double ir_gain = 1;   // IR illuminator power (relative)
  double sun_gain = 0;  // directional ambient light (relative)
  Expression expression;  // already scaled by SimOptions::expressions
};

class Scenario {
 public:
  // Builds options.scenario; errors for an unknown name. `gaze_origin` is in the head frame.
  static Status Create(const SimOptions& options, const std::vector<Zone>& zones,
                       const cv::Vec3d& gaze_origin, std::unique_ptr<Scenario>* out);

  double duration_s() const { return duration_; }
  double brightness() const { return brightness_; }    // default mean face grey level
  double exposure_ms() const { return exposure_ms_; }  // default exposure
  const cv::Vec3d& sun_dir() const { return sun_dir_; }  // unit, towards the source
  SceneState at(double t) const;

 private:
  Scenario() = default;
  void build_sweeps(const std::string& name, double seconds, std::mt19937* rng);
  void build_fast(double seconds, std::mt19937* rng);
  void build_driving(double seconds, bool night, const std::vector<Zone>& zones,
                     std::mt19937* rng);
  void add_sway(double scale, std::mt19937* rng);
  void add_blinks(double rate_hz, double t_end, double long_fraction, std::mt19937* rng);
  void add_hand_pass(double t0, double duration, std::mt19937* rng);
  void add_phone_call(double seconds, std::mt19937* rng);

  double duration_ = 12, brightness_ = 80, exposure_ms_ = 8;
  cv::Vec3d head0_{0, 0, 750}, gaze_origin_{0, 0, 0}, sun_dir_{0.6, -0.5, -0.62};
  Track yaw_, pitch_, roll_, tx_, ty_, tz_;
  bool gaze_driven_ = false;  // eyes follow a camera-frame gaze target (VOR) instead of eye_*
  Track gaze_yaw_, gaze_pitch_, eye_yaw_, eye_pitch_, open_{1.0};
  Wobble sway_[6];  // x, y, z mm; yaw, pitch, roll deg
  std::vector<Blink> blinks_;
  struct HandPass {
    double t0, duration;
    cv::Vec3d from, via, to;
    double roll0, roll1;
  };
  std::vector<HandPass> hands_;
  Track ir_{1.0}, sun_{0.0};
  Track jaw_, smile_, brow_;  // expression parameters before the scale
  double expression_scale_ = 1;
};

}  // namespace gazeflow
