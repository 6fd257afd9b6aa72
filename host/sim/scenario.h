// Scenarios: seeded, smooth time lines of head pose, eye rotation, eyelids, facial
// expressions, occluding hands and illumination. Every scenario opens with ~1 s of the
// neutral frontal face looking at the right camera (yaw = pitch = roll = 0), when a tracker
// builds its model (§4, docs/formats.md).
//   yaw_sweep     head yaw to +90, across to -90 and back (12 s)
//   pitch_roll    pitch down/up +-30, then roll +-30 (12 s)
//   driving       glances between road, mirrors, dashboard, GPS, phone and tachograph with
//                 head-eye coordination, saccades, blinks, head translation, sunlight (30 s)
//   night         driving in very low light, headlight flashes, hands over the face,
//                 drowsy half-closed eyes (30 s)
//   drowsy        driving (the same head and gaze for the same seed) by a tired driver: long
//                 closures of ~1.4, ~2.2 and ~3.4 s, the longer two with the head nodding,
//                 an unresponsive stare of ~4-5 s (eyes open, gaze and head frozen), slow
//                 long blinks, a spell of heavy lids, lids drooping over the session (30 s)
//   fast          head turns up to 200 deg/s (10 s)
//   talking       driving (the same head, gaze and light for the same seed) on a phone call:
//                 talking spells (jaw at 3-6 syllables/s), smiles, raised brows (30 s)
//   pitch_wide    pitch down to +45 and up to -45, then the four corners of yaw +-60 with
//                 pitch +-30, back to frontal (15 s)
//   sweep_repeat  three yaw sweeps +90 / -90 / 0 with 2 s frontal holds between (30 s)
//   soak          an hour of driving glances in blocks of ~50 s, each with the hard cases of
//                 real sessions (REALISM.md): the head leaves the view (leaning out to the
//                 passenger seat or the window, bending down out of the image, turning away
//                 past 90 deg), a hand passing or resting over the face, black frames (3600 s;
//                 not listed by sim_scenario_names(): for in-memory runs, perf/bench_soak.cc)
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
  YawPitchRoll head;          // right_from_head, docs/formats.md convention
  cv::Vec3d head_t{0, 0, 0};  // head centre, right camera frame, mm
  double eye_yaw_deg = 0, eye_pitch_deg = 0;  // eye-in-head
  double eye_open = 1;
  bool hand = false;                       // a hand is in the scene
  cv::Matx33d hand_R = cv::Matx33d::eye();  // right_from_hand
  cv::Vec3d hand_t{0, 0, 0};
  double ir_gain = 1;   // IR illuminator power (relative)
  double sun_gain = 0;  // directional ambient light (relative)
  Expression expression;  // already scaled by SimOptions::expressions
  bool black = false;     // a dropout frame (camera or illuminator): both images all zero
};

// The scripted hard cases of a scenario (only `soak` has any), for per-condition evaluation.
enum class SceneEventKind {
  kLeanOut,   // the head leaves the image sideways (passenger seat, window)
  kBendDown,  // the head leaves the image downwards (picking something up)
  kTurnAway,  // the head turns past 90 deg (looking back), staying in the image
  kHandPass,  // a hand crosses the face
  kHandHold,  // a hand comes up and rests over the face, then leaves
  kBlack,     // black frames
};
const char* scene_event_name(SceneEventKind kind);

struct SceneEvent {
  SceneEventKind kind;
  double t0 = 0, t1 = 0;  // the event: the head starts moving away ... is back at a driving pose
  // The head is fully away (out of both images, or turned past 90 deg) over [away0, away1];
  // for a hand hold the hand rests there, for black frames it is the black interval.
  double away0 = 0, away1 = 0;
  bool departure() const {
    return kind == SceneEventKind::kLeanOut || kind == SceneEventKind::kBendDown ||
           kind == SceneEventKind::kTurnAway;
  }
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
  // The hard cases, in time order (empty but for `soak`).
  const std::vector<SceneEvent>& events() const { return events_; }
  // `drowsy`'s long closures, in time order (empty for the other scenarios).
  const std::vector<Closure>& closures() const { return closures_; }
  // An unresponsive stare (`drowsy`): head pose and eye angles slow to a stop over
  // [t0 - ramp_in, t0], are held exactly over [t0, t1] (no sway), the eyes open and unblinking,
  // and come back to the scenario's motion over [t1, t1 + ramp_out].
  struct Stare {
    double t0 = 0, t1 = 0, ramp_in = 0.4, ramp_out = 0.6;
    bool active() const { return t1 > t0; }
  };
  const Stare& stare() const { return stare_; }

 private:
  Scenario() = default;
  void build_sweeps(const std::string& name, double seconds, std::mt19937* rng);
  void build_fast(double seconds, std::mt19937* rng);
  void build_driving(double seconds, bool night, const std::vector<Zone>& zones,
                     std::mt19937* rng);
  // Glances between the cabin zones from t until a glance ends after t_end (build_driving's
  // loop); `current` is the target looked at (-1: none yet). Returns the time after the last.
  double add_glances(double t, double t_end, const std::vector<Zone>& zones, std::mt19937* rng,
                     int* current);
  void build_soak(double seconds, double fps, const std::vector<Zone>& zones, std::mt19937* rng);
  // The head leaves the view (kind) at t, stays away `hold` s and comes back to the road;
  // returns the time it is back.
  double add_departure(double t, SceneEventKind kind, double hold, const std::vector<Zone>& zones,
                       std::mt19937* rng);
  void add_sway(double scale, std::mt19937* rng);
  void add_blinks(double rate_hz, double t_end, double long_fraction, std::mt19937* rng);
  void add_hand_pass(double t0, double duration, std::mt19937* rng);
  // A hand comes up over the lower face in duration / 2, rests there `hold` s (with a small
  // tremor) and leaves in duration / 2.
  void add_hand_hold(double t0, double duration, double hold, std::mt19937* rng);
  void add_phone_call(double seconds, std::mt19937* rng);
  void add_drowsiness(double seconds, std::mt19937* rng);
  // at() without the stare.
  SceneState moving_at(double t) const;

  double duration_ = 12, brightness_ = 80, exposure_ms_ = 8;
  cv::Vec3d head0_{0, 0, 750}, gaze_origin_{0, 0, 0}, sun_dir_{0.6, -0.5, -0.62};
  Track yaw_, pitch_, roll_, tx_, ty_, tz_;
  bool gaze_driven_ = false;  // eyes follow a camera-frame gaze target (VOR) instead of eye_*
  Track gaze_yaw_, gaze_pitch_, eye_yaw_, eye_pitch_, open_{1.0};
  Wobble sway_[6];  // x, y, z mm; yaw, pitch, roll deg
  std::vector<Blink> blinks_;
  std::vector<Closure> closures_;
  Stare stare_;
  // `drowsy`: the upper lid's open position sinks from 1 to 1 - droop_ over the session
  // (a smooth step from the end of the frontal start to the end); eye_open is at most that.
  double droop_ = 0;
  struct HandPass {
    double t0, duration;
    cv::Vec3d from, via, to;
    double roll0, roll1;
    double hold = 0;  // seconds resting at `via` (add_hand_hold); 0 = a plain pass
  };
  std::vector<HandPass> hands_;
  struct Interval {
    double t0, t1;  // [t0, t1)
  };
  std::vector<Interval> black_;  // black frames, in time order
  std::vector<SceneEvent> events_;
  Track ir_{1.0}, sun_{0.0};
  Track jaw_, smile_, brow_;  // expression parameters before the scale
  double expression_scale_ = 1;
};

}  // namespace gazeflow
