// Scenario time lines.
#include "host/sim/scenario.h"

#include <algorithm>
#include <cmath>

#include "host/io/zones_yaml.h"

namespace gazeflow {
namespace {

constexpr double kFrontal = 1.2;  // seconds of frontal face at the start
constexpr double kDeg = M_PI / 180.0;

double uniform(std::mt19937* rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(*rng);
}

// Where a cabin zone is looked at from `origin`: the gaze angles (eye convention).
void zone_angles(const std::vector<Zone>& zones, const char* name, const cv::Vec3d& origin,
                 double* yaw, double* pitch) {
  *yaw = *pitch = 0;
  for (const auto& z : zones)
    if (z.name == name) {
      cv::Vec3d dir = z.center - origin;
      eye_angles_from_direction(dir / cv::norm(dir), yaw, pitch);
    }
}

}  // namespace

const char* scene_event_name(SceneEventKind kind) {
  switch (kind) {
    case SceneEventKind::kLeanOut: return "lean_out";
    case SceneEventKind::kBendDown: return "bend_down";
    case SceneEventKind::kTurnAway: return "turn_away";
    case SceneEventKind::kHandPass: return "hand_pass";
    case SceneEventKind::kHandHold: return "hand_hold";
    case SceneEventKind::kBlack: return "black";
  }
  return "?";
}

Status Scenario::Create(const SimOptions& o, const std::vector<Zone>& zones,
                        const cv::Vec3d& gaze_origin, std::unique_ptr<Scenario>* out) {
  if (Status s = o.Check(); !s) return s;
  std::unique_ptr<Scenario> sc(new Scenario());
  sc->head0_ = cv::Vec3d(0, 0, o.head_distance_mm);
  sc->gaze_origin_ = gaze_origin;
  sc->tx_ = Track(sc->head0_[0]);
  sc->ty_ = Track(sc->head0_[1]);
  sc->tz_ = Track(sc->head0_[2]);
  std::mt19937 rng(o.seed);
  const std::string& n = o.scenario;
  if (n == "yaw_sweep" || n == "pitch_roll") {
    sc->build_sweeps(n, o.seconds > 0 ? o.seconds : 12, &rng);
  } else if (n == "pitch_wide") {
    sc->build_sweeps(n, o.seconds > 0 ? o.seconds : 15, &rng);
  } else if (n == "sweep_repeat") {
    sc->build_sweeps(n, o.seconds > 0 ? o.seconds : 30, &rng);
  } else if (n == "fast") {
    sc->build_fast(o.seconds > 0 ? o.seconds : 10, &rng);
  } else if (n == "driving" || n == "night" || n == "talking") {
    sc->build_driving(o.seconds > 0 ? o.seconds : 30, n == "night", zones, &rng);
    if (n == "talking") {
      // The face has its own stream, so `talking` moves the head exactly as `driving` does
      // for the same seed: the two differ only by the expressions.
      std::seed_seq seq{o.seed, 0x7A1Cu};
      std::mt19937 face_rng(seq);
      sc->add_phone_call(sc->duration_, &face_rng);
    }
  } else if (n == "drowsy") {
    // `driving`'s head and gaze for the same seed; the drowsiness has its own stream.
    sc->build_driving(o.seconds > 0 ? o.seconds : 30, false, zones, &rng);
    std::seed_seq seq{o.seed, 0xD205u};
    std::mt19937 drowsy_rng(seq);
    sc->add_drowsiness(sc->duration_, &drowsy_rng);
  } else if (n == "soak") {
    sc->build_soak(o.seconds > 0 ? o.seconds : 3600, o.fps, zones, &rng);
  } else {
    return Status::Error("unknown scenario '" + n + "'");
  }
  if (!o.illumination_changes) {
    sc->ir_ = Track(1.0);
    sc->sun_ = Track(n == "night" ? 0.0 : 0.2);
  }
  if (!o.occluders) {
    sc->hands_.clear();
    std::erase_if(sc->events_, [](const SceneEvent& e) {
      return e.kind == SceneEventKind::kHandPass || e.kind == SceneEventKind::kHandHold;
    });
  }
  sc->expression_scale_ = o.expressions;
  *out = std::move(sc);
  return Status::Ok();
}

void Scenario::add_sway(double scale, std::mt19937* rng) {
  // Slow postural sway plus a little cabin vibration; zero at t = 0 would need phases of 0,
  // so the sway fades in after the frontal second instead (see at()).
  const double amp[6] = {6, 4, 9, 1.5, 1.2, 1.2};
  for (int k = 0; k < 6; ++k) {
    sway_[k].add(scale * amp[k], uniform(rng, 0.05, 0.15), uniform(rng, 0, 2 * M_PI));
    sway_[k].add(scale * amp[k] * 0.4, uniform(rng, 0.2, 0.5), uniform(rng, 0, 2 * M_PI));
    sway_[k].add(scale * amp[k] * 0.04, uniform(rng, 3.5, 5.5), uniform(rng, 0, 2 * M_PI));
  }
}

void Scenario::add_blinks(double rate_hz, double t_end, double long_fraction,
                          std::mt19937* rng) {
  std::exponential_distribution<double> gap(rate_hz);
  for (double t = kFrontal + gap(*rng); t < t_end - 0.5; t += 0.4 + gap(*rng)) {
    Blink b;
    b.t0 = t;
    b.duration = uniform(rng, 0.0, 1.0) < long_fraction ? uniform(rng, 0.4, 0.7)
                                                         : uniform(rng, 0.18, 0.3);
    blinks_.push_back(b);
  }
}

void Scenario::add_hand_pass(double t0, double duration, std::mt19937* rng) {
  // The driver's right hand (at -x) comes up in front of the face, crosses it and leaves.
  HandPass h;
  h.t0 = t0;
  h.duration = duration;
  const cv::Vec3d c = head0_;
  h.from = c + cv::Vec3d(-260, 330, -150);
  h.via = c + cv::Vec3d(uniform(rng, -40, 30), uniform(rng, -10, 40), -175);
  h.to = c + cv::Vec3d(uniform(rng, 150, 240), 320, -140);
  h.roll0 = uniform(rng, -40, -20);
  h.roll1 = uniform(rng, 15, 35);
  hands_.push_back(h);
}

void Scenario::add_hand_hold(double t0, double duration, double hold, std::mt19937* rng) {
  // The right hand comes up to the lower face (rubbing the nose, a hand on the chin, a cup),
  // rests there and goes back down the way it came.
  HandPass h;
  h.t0 = t0;
  h.duration = duration;
  h.hold = hold;
  const cv::Vec3d c = head0_;
  h.from = c + cv::Vec3d(-260, 330, -150);
  h.via = c + cv::Vec3d(uniform(rng, -30, 30), uniform(rng, 15, 45), -165);
  h.to = c + cv::Vec3d(uniform(rng, -280, -200), 330, -140);
  h.roll0 = uniform(rng, -40, -20);
  h.roll1 = uniform(rng, -10, 10);
  hands_.push_back(h);
}

void Scenario::build_sweeps(const std::string& name, double seconds, std::mt19937* rng) {
  duration_ = seconds;
  // The schedules below are written for their default lengths and stretched to `seconds`.
  const double nominal = name == "pitch_wide" ? 15.0 : name == "sweep_repeat" ? 30.0 : 12.0;
  const double k = (seconds - kFrontal) / (nominal - kFrontal);  // time scale of the schedule
  auto at = [&](double t) { return kFrontal + (t - kFrontal) * k; };
  if (name == "yaw_sweep") {
    yaw_.move(at(1.2), 3.0 * k, 90);
    yaw_.move(at(4.6), 5.0 * k, -90);
    yaw_.move(at(10.0), 1.8 * k, 0);
  } else if (name == "sweep_repeat") {
    // Each sweep ends frontal and is followed by a 2 s hold: the drift a tracker accumulates
    // over a sweep shows as a pose error at the held frontal face.
    for (int i = 0; i < 3; ++i) {
      const double t0 = 1.2 + i * 9.7;
      yaw_.move(at(t0), 2.0 * k, 90);
      yaw_.move(at(t0 + 2.25), 3.4 * k, -90);
      yaw_.move(at(t0 + 5.9), 1.8 * k, 0);
    }
  } else if (name == "pitch_wide") {
    // Positive pitch looks down (docs/formats.md: R = Ry Rx Rz, y down), as in pitch_roll.
    pitch_.move(at(1.2), 1.5 * k, 45);
    pitch_.move(at(3.0), 2.4 * k, -45);
    pitch_.move(at(5.7), 1.1 * k, 0);
    // Then the four corners of yaw +-60 x pitch +-30, and back to frontal.
    const double corners[][4] = {{7.0, 1.2, 60, 30},   {8.4, 1.9, -60, -30}, {10.5, 0.9, -60, 30},
                                 {11.6, 1.9, 60, -30}, {13.7, 1.0, 0, 0}};
    for (const auto& c : corners) {
      yaw_.move(at(c[0]), c[1] * k, c[2]);
      pitch_.move(at(c[0]), c[1] * k, c[3]);
    }
  } else {
    pitch_.move(at(1.2), 1.6 * k, 30);
    pitch_.move(at(3.0), 2.4 * k, -30);
    pitch_.move(at(5.6), 1.2 * k, 0);
    roll_.move(at(6.9), 1.4 * k, 30);
    roll_.move(at(8.5), 2.2 * k, -30);
    roll_.move(at(10.9), 1.0 * k, 0);
  }
  // A few small saccades of the eyes in the head, back to the centre.
  for (double t = kFrontal + uniform(rng, 0.8, 1.6); t < seconds - 1.0; t += uniform(rng, 1.0, 2.0)) {
    eye_yaw_.move(t, 0.05, uniform(rng, -10, 10));
    eye_pitch_.move(t, 0.05, uniform(rng, -6, 6));
  }
  eye_yaw_.move(seconds - 0.8, 0.05, 0);
  eye_pitch_.move(seconds - 0.8, 0.05, 0);
  add_sway(0.3, rng);
  add_blinks(0.25, seconds, 0.0, rng);
  sun_ = Track(0.2);
}

void Scenario::add_drowsiness(double seconds, std::mt19937* rng) {
  // A tired driver (REALISM.md "drowsiness"): three long closures (a microsleep of about
  // 1.4 s, one of about 2.2 s with the head sinking, one of about 3.4 s with a deeper nod,
  // each reopening with the head jerking back), an unresponsive stare between the first two
  // (eyes open, gaze and head frozen), slow long blinks, a spell of heavy lids, and lids that
  // droop over the session. The draws of the closures, blinks and heavy lids come first, in
  // their original order; the stare's and the droop's are appended after them.
  const double span = seconds - kFrontal;
  const double at[3] = {0.28, 0.55, 0.8}, hold_lo[3] = {1.2, 2.0, 3.2}, hold_hi[3] = {1.6, 2.4, 3.6};
  const double nod_lo[3] = {0, 12, 18}, nod_hi[3] = {0, 16, 24};
  for (int k = 0; k < 3; ++k) {
    Closure c;
    c.t0 = kFrontal + span * (at[k] + uniform(rng, -0.03, 0.03));
    c.closing = uniform(rng, 0.25, 0.4);
    c.hold = uniform(rng, hold_lo[k], hold_hi[k]);
    c.opening = uniform(rng, 0.3, 0.5);
    c.nod_deg = uniform(rng, nod_lo[k], nod_hi[k]);
    if (c.end() + 0.5 < seconds) closures_.push_back(c);
  }
  std::exponential_distribution<double> gap(0.12);
  for (double t = kFrontal + gap(*rng); t < seconds - 1.0; t += 0.8 + gap(*rng)) {
    Blink b;
    b.t0 = t;
    b.duration = uniform(rng, 0.45, 0.8);
    bool clear = true;  // not inside a long closure
    for (const Closure& c : closures_) clear = clear && (b.t0 + b.duration < c.t0 || b.t0 > c.end());
    if (clear) blinks_.push_back(b);
  }
  // Heavy lids between the second and the third closure (at 64-70 % of the span), clear of
  // the stare; they may run into the third closure (the lids sag, then shut).
  const double heavy = kFrontal + span * (uniform(rng, 0.38, 0.44) + 0.26);
  open_.move(heavy, 1.0, uniform(rng, 0.6, 0.7));
  open_.move(heavy + uniform(rng, 2.5, 3.5), 0.8, 1.0);

  // The unresponsive stare: 4-5 s centred at 42 % of the span, its ramps kept 0.3 s clear of
  // the first and second closures (shortened to fit; none when less than 2 s would be left).
  Stare st;
  const double want = uniform(rng, 4.0, 5.0);
  double lo = kFrontal + 1.0 + st.ramp_in, hi = seconds - 1.0 - st.ramp_out;
  const double centre = kFrontal + span * 0.42;
  for (const Closure& c : closures_) {
    if (c.end() <= centre) lo = std::max(lo, c.end() + 0.3 + st.ramp_in);
    else hi = std::min(hi, c.t0 - 0.3 - st.ramp_out);
  }
  const double d = std::min(want, hi - lo);
  if (d >= 2.0) {
    st.t0 = std::clamp(centre - d / 2, lo, hi - d);
    st.t1 = st.t0 + d;
    stare_ = st;
    // The eyes stay open through it: no blink starts or ends in the stare or its ramps.
    std::erase_if(blinks_, [&](const Blink& b) {
      return b.t0 + b.duration > st.t0 - st.ramp_in && b.t0 < st.t1 + st.ramp_out;
    });
    // Nor does a hand move over the face then: a pass that would overlap it comes 0.5 s after
    // it, or after the closure it would then cross (a sleeping driver does not lift a hand);
    // dropped when it would not end 0.5 s before the end.
    std::vector<HandPass> kept;
    for (HandPass h : hands_) {
      const double span_h = h.duration + h.hold;
      auto crosses = [&](double a, double b) { return h.t0 + span_h > a - 0.3 && h.t0 < b + 0.3; };
      if (crosses(st.t0 - st.ramp_in, st.t1 + st.ramp_out)) {
        h.t0 = st.t1 + st.ramp_out + 0.5;
        for (const Closure& c : closures_)  // in time order
          if (crosses(c.t0, c.end())) h.t0 = c.end() + 0.5;
        if (h.t0 + span_h + 0.5 > seconds) continue;
      }
      kept.push_back(h);
    }
    hands_ = std::move(kept);
  }
  // The lids droop: 17-23 % lower at the end of the session.
  droop_ = uniform(rng, 0.17, 0.23);
}

void Scenario::add_phone_call(double seconds, std::mt19937* rng) {
  // A hands-free call (§7.4, table 7.3; figure 7.14 shows the deformation talking causes):
  // talking spells of 1.5-5 s alternate with listening pauses. In a spell every syllable
  // opens the jaw (amplitude 0.2-0.8) and nearly closes it again, 3-6 syllables a second,
  // with short gaps between words.
  double t = kFrontal + uniform(rng, 0.3, 1.0);
  while (t < seconds - 0.5) {
    const double spell_end = std::min(seconds - 0.3, t + uniform(rng, 1.5, 5.0));
    const double rate = uniform(rng, 3.0, 6.0);
    while (t < spell_end) {
      const double period = 1.0 / std::clamp(rate * uniform(rng, 0.85, 1.15), 3.0, 6.0);
      jaw_.move(t, 0.45 * period, uniform(rng, 0.2, 0.8));
      jaw_.move(t + 0.45 * period, 0.55 * period, uniform(rng, 0.0, 0.06));
      t += period;
      if (uniform(rng, 0, 1) < 0.12) t += uniform(rng, 0.12, 0.35);
    }
    jaw_.move(t, 0.15, 0);
    t += uniform(rng, 0.6, 2.5);
  }
  // Smiles and raised brows of 0.5-2 s (onset and release included), now and then.
  auto events = [&](Track* tr, double first, double gap_lo, double gap_hi, double amp_lo) {
    for (double t0 = kFrontal + first; t0 < seconds - 2.2; t0 += uniform(rng, gap_lo, gap_hi)) {
      const double d = uniform(rng, 0.5, 2.0), ramp = std::min(0.3, d / 3);
      tr->move(t0, ramp, uniform(rng, amp_lo, 1.0));
      tr->move(t0 + d - ramp, ramp, 0);
    }
  };
  events(&smile_, uniform(rng, 1.0, 4.0), 3.0, 8.0, 0.4);
  events(&brow_, uniform(rng, 2.0, 5.0), 4.0, 9.0, 0.5);
}

void Scenario::build_fast(double seconds, std::mt19937* rng) {
  duration_ = seconds;
  // Peak speeds of 200 deg/s (yaw) and 150 deg/s (pitch), repeated until the end.
  struct Step {
    int axis;  // 0 yaw, 1 pitch
    double value, hold;
  };
  const Step pattern[] = {{0, 60, 0.3}, {0, -60, 0.3}, {0, 0, 0.4}, {1, 25, 0.2}, {1, -20, 0.2},
                          {1, 0, 0.4},  {0, -70, 0.3}, {0, 45, 0.3}, {0, 0, 0.6}};
  double t = kFrontal;
  for (int i = 0;; ++i) {
    const Step& s = pattern[i % 9];
    Track& tr = s.axis == 0 ? yaw_ : pitch_;
    const double speed = (s.axis == 0 ? 200 : 150) * uniform(rng, 0.9, 1.0);
    const double dur = 1.875 * std::abs(s.value - tr.end_value()) / speed;
    if (t + dur > seconds - 0.3) break;
    tr.move_at_speed(t, speed, s.value);
    t += dur + s.hold;
  }
  yaw_.move(std::max(t, yaw_.end_time()), 0.6, 0);
  pitch_.move(std::max(t, pitch_.end_time()), 0.4, 0);
  add_sway(0.3, rng);
  add_blinks(0.2, seconds, 0.0, rng);
  sun_ = Track(0.2);
}

double Scenario::add_glances(double t, double t_end, const std::vector<Zone>& zones,
                             std::mt19937* rng, int* current) {
  struct Target {
    const char* zone;
    double weight, dwell_lo, dwell_hi;
  };
  const Target targets[] = {{"road_center", 40, 1.5, 4.0}, {"mirror_left", 12, 0.6, 1.3},
                            {"mirror_right", 10, 0.6, 1.3}, {"dashboard", 10, 0.5, 1.2},
                            {"gps", 8, 0.8, 1.8},          {"phone", 7, 1.2, 3.0},
                            {"road_left", 5, 0.6, 1.5},    {"road_right", 5, 0.6, 1.5},
                            {"tachograph", 3, 0.6, 1.2}};
  std::vector<double> w;
  for (const auto& t : targets) w.push_back(t.weight);
  std::discrete_distribution<int> pick(w.begin(), w.end());
  auto find = [&](const char* name) -> const Zone* {
    for (const auto& z : zones)
      if (z.name == name) return &z;
    return nullptr;
  };
  const cv::Vec3d origin = head0_ + gaze_origin_;
  while (t < t_end) {
    int next = *current == -1 || (*current != 0 && uniform(rng, 0, 1) < 0.85) ? 0 : pick(*rng);
    if (next == *current) next = 0;
    if (next == *current) next = 1 + static_cast<int>(uniform(rng, 0, 8));
    const Target& tg = targets[next];
    const Zone* z = find(tg.zone);
    if (!z) break;
    // Aim somewhere inside the zone, not always at its centre.
    cv::Vec3d dir = z->center - origin;
    dir /= cv::norm(dir);
    double gy, gp;
    eye_angles_from_direction(dir, &gy, &gp);
    const double spread = 0.35 * z->radius_deg;
    gy += uniform(rng, -spread, spread);
    gp += uniform(rng, -spread, spread);
    // Head-eye coordination: the head takes most of a large shift, little of a small one.
    const double hy = gy * (std::abs(gy) > 35 ? 0.85 : 0.55);
    const double hp = gp * (gp > 20 ? 0.6 : 0.45);
    const double dg = std::hypot(gy - gaze_yaw_.end_value(), gp - gaze_pitch_.end_value());
    const double saccade = 0.025 + 0.0022 * dg;  // main sequence
    gaze_yaw_.move(t, saccade, gy);
    gaze_pitch_.move(t, saccade, gp);
    const double dh = std::hypot(hy - yaw_.end_value(), hp - pitch_.end_value());
    const double head_dur = 0.35 + dh / 120.0;
    yaw_.move(t + 0.05, head_dur, hy);
    pitch_.move(t + 0.05, head_dur, hp);
    roll_.move(t + 0.05, head_dur, -0.08 * hy + uniform(rng, -3, 3));
    // Lean towards the far mirror, a little forward when looking down.
    const bool far_mirror = std::string(tg.zone) == "mirror_right";
    tx_.move(t + 0.05, head_dur, head0_[0] + (far_mirror ? -35 : uniform(rng, -10, 10)));
    tz_.move(t + 0.05, head_dur, head0_[2] + (far_mirror ? -40 : gp > 20 ? -20 : uniform(rng, -15, 15)));
    if (dg > 25 && uniform(rng, 0, 1) < 0.4) blinks_.push_back({t + 0.02, 0.22, 1.0});
    t += std::max(saccade, head_dur + 0.05) + uniform(rng, tg.dwell_lo, tg.dwell_hi);
    *current = next;
  }
  return t;
}

void Scenario::build_driving(double seconds, bool night, const std::vector<Zone>& zones,
                             std::mt19937* rng) {
  duration_ = seconds;
  gaze_driven_ = true;
  if (night) {
    brightness_ = 40;
    exposure_ms_ = 16;  // low light: longer exposure, more motion blur (§7.4.1)
    // Oncoming headlights shine in through the windscreen, from ahead of the driver.
    const double a = kCabinCameraTiltDeg * kDeg;
    sun_dir_ = cv::Vec3d(0.1, -std::sin(a) - 0.1, -std::cos(a));
    sun_dir_ /= cv::norm(sun_dir_);
  }
  double t = kFrontal;
  int current = -1;
  t = add_glances(t, seconds - 0.8, zones, rng, &current);
  // Back to the road at the end.
  for (Track* tr : {&gaze_yaw_, &gaze_pitch_, &yaw_, &pitch_, &roll_})
    tr->move(std::max(t, tr->end_time()), 0.4, 0);
  add_sway(1.0, rng);
  add_blinks(night ? 0.3 : 0.22, seconds, night ? 0.3 : 0.0, rng);

  // Illumination: daylight with shadows of bridges and sun patches; at night headlights.
  sun_ = Track(night ? 0.0 : 0.22);
  ir_ = Track(1.0);
  const int events = night ? 5 : 3;
  for (int e = 0; e < events; ++e) {
    const double t0 = kFrontal + (seconds - kFrontal) * (e + uniform(rng, 0.2, 0.8)) / events;
    if (t0 + 1.5 > seconds) break;
    if (night) {
      sun_.move(t0, 0.4, uniform(rng, 0.3, 0.6));
      sun_.move(t0 + 0.6, 0.5, 0.0);
    } else {
      const double v = e % 2 ? 0.02 : 0.5;
      sun_.move(t0, 0.3, v);
      sun_.move(t0 + 1.0, 0.4, 0.22);
    }
    ir_.move(t0, 0.5, uniform(rng, 0.92, 1.06));
  }
  // Hands over the face.
  const int passes = night ? 3 : 1;
  for (int p = 0; p < passes; ++p) {
    const double t0 = kFrontal + (seconds - kFrontal) * (p + uniform(rng, 0.35, 0.6)) / passes;
    if (t0 + 2.0 < seconds) add_hand_pass(t0, uniform(rng, 1.4, 2.0), rng);
  }
  if (night) {
    // Drowsy spells with half-closed eyes.
    for (int d = 0; d < 2; ++d) {
      const double t0 = kFrontal + (seconds - kFrontal) * (0.2 + 0.45 * d + uniform(rng, 0, 0.1));
      if (t0 + 4 > seconds) break;
      open_.move(t0, 0.8, uniform(rng, 0.4, 0.6));
      open_.move(t0 + uniform(rng, 2.0, 3.0), 0.6, 1.0);
    }
  }
}

double Scenario::add_departure(double t, SceneEventKind kind, double hold,
                               const std::vector<Zone>& zones, std::mt19937* rng) {
  // Where the head goes (from head0_) and how it is turned there. Positive yaw turns the face
  // towards -x, the driver's right: the passenger seat of a left-hand-drive cab.
  cv::Vec3d d(0, 0, 0);
  double yaw = 0, pitch = 0;
  const double roll = uniform(rng, -6, 6);
  if (kind == SceneEventKind::kLeanOut) {
    if (uniform(rng, 0, 1) < 0.5) {  // to the passenger seat: right and a little down
      d = cv::Vec3d(-uniform(rng, 620, 700), uniform(rng, 100, 220), uniform(rng, -60, 20));
      yaw = uniform(rng, 25, 50);
      pitch = uniform(rng, 10, 30);
    } else {  // to the window: left and forward, past the left camera's view
      d = cv::Vec3d(uniform(rng, 570, 630), uniform(rng, -30, 30), -uniform(rng, 240, 280));
      yaw = -uniform(rng, 25, 45);
      pitch = uniform(rng, -5, 10);
    }
  } else if (kind == SceneEventKind::kBendDown) {  // picking something up from the floor
    d = cv::Vec3d(uniform(rng, -120, 60), uniform(rng, 480, 540), -uniform(rng, 60, 120));
    yaw = uniform(rng, -20, 20);
    pitch = uniform(rng, 50, 70);
  } else {  // looking back into the cab, past 90 deg, the head staying in the image
    d = cv::Vec3d(uniform(rng, -40, 40), uniform(rng, -20, 40), uniform(rng, -20, 30));
    yaw = (uniform(rng, 0, 1) < 0.5 ? 1 : -1) * uniform(rng, 120, 160);
    pitch = uniform(rng, -10, 15);
  }
  auto move_all = [&](double t0, double dur, const cv::Vec3d& pos, double y, double p, double r,
                      double gy, double gp) {
    yaw_.move(t0, dur, y);
    pitch_.move(t0, dur, p);
    roll_.move(t0, dur, r);
    tx_.move(t0, dur, pos[0]);
    ty_.move(t0, dur, pos[1]);
    tz_.move(t0, dur, pos[2]);
    gaze_yaw_.move(t0, dur, gy);
    gaze_pitch_.move(t0, dur, gp);
  };
  SceneEvent e{kind};
  e.t0 = t;
  const double turn_out = std::hypot(yaw - yaw_.end_value(), pitch - pitch_.end_value());
  const double out = 0.5 + turn_out / 150.0 + cv::norm(d) / 900.0;
  // The eyes look where the head goes (gaze angles ~ head angles, within the eyes' range).
  move_all(t, out, head0_ + d, yaw, pitch, roll, yaw, pitch);
  e.away0 = t + out;
  e.away1 = e.away0 + hold;
  // Back to the road ahead, where the driver sat.
  double gy, gp;
  zone_angles(zones, "road_center", head0_ + gaze_origin_, &gy, &gp);
  gy += uniform(rng, -2, 2);
  gp += uniform(rng, -2, 2);
  const double back = 0.5 + std::hypot(yaw - 0.55 * gy, pitch - 0.45 * gp) / 150.0 + cv::norm(d) / 900.0;
  move_all(e.away1, back,
           head0_ + cv::Vec3d(uniform(rng, -10, 10), 0, uniform(rng, -15, 15)), 0.55 * gy,
           0.45 * gp, uniform(rng, -3, 3), gy, gp);
  e.t1 = e.away1 + back;
  events_.push_back(e);
  return e.t1 + uniform(rng, 0.5, 1.5);
}

void Scenario::build_soak(double seconds, double fps, const std::vector<Zone>& zones,
                          std::mt19937* rng) {
  duration_ = seconds;
  gaze_driven_ = true;
  sun_ = Track(0.22);
  ir_ = Track(1.0);
  // Black frames covering n whole frames from the first frame at or after t0.
  auto add_black = [&](double t0, int n) {
    const double f0 = std::ceil(t0 * fps - 1e-9);
    const Interval iv{(f0 - 0.5) / fps, (f0 + n - 0.5) / fps};
    black_.push_back(iv);
    events_.push_back({SceneEventKind::kBlack, iv.t0, iv.t1, iv.t0, iv.t1});
  };
  const SceneEventKind departures[4] = {SceneEventKind::kLeanOut, SceneEventKind::kBendDown,
                                        SceneEventKind::kTurnAway, SceneEventKind::kLeanOut};
  double t = kFrontal;
  int current = -1;
  auto fits = [&](double d) { return t + d < seconds - 2; };
  // Blocks of ~50 s: glances, a departure (every third one long: 6-10 s away), glances with a
  // hand (a pass, or a hand resting 1.5-4 s), glances with a black frame and a black burst.
  for (int block = 0;; ++block) {
    t = add_glances(t, std::min(seconds - 2, t + uniform(rng, 12, 25)), zones, rng, &current);
    if (!fits(18)) break;
    const double hold = block % 3 == 2 ? uniform(rng, 6, 10) : uniform(rng, 1, 4);
    t = add_departure(t, departures[block % 4], hold, zones, rng);
    current = 0;
    t = add_glances(t, t + uniform(rng, 6, 12), zones, rng, &current);
    if (!fits(14)) break;
    double span;
    if (block % 2 == 0) {
      span = uniform(rng, 1.4, 2.0);
      add_hand_pass(t, span, rng);
      events_.push_back({SceneEventKind::kHandPass, t, t + span, t, t + span});
    } else {
      const double reach = uniform(rng, 1.0, 1.4), rest = uniform(rng, 1.5, 4.0);
      add_hand_hold(t, reach, rest, rng);
      span = reach + rest;
      events_.push_back({SceneEventKind::kHandHold, t, t + span, t + reach / 2, t + reach / 2 + rest});
    }
    // Sunlight: a patch or a shadow, and the illuminator's power drifting.
    const double ts = t + span + uniform(rng, 0.5, 2.0);
    sun_.move(ts, 0.3, block % 2 ? 0.02 : 0.5);
    sun_.move(ts + 1.0, 0.4, 0.22);
    ir_.move(ts, 0.5, uniform(rng, 0.92, 1.06));
    add_black(t + span + uniform(rng, 1.0, 3.0), 1);
    add_black(t + span + uniform(rng, 4.0, 6.0),
              std::max(2, static_cast<int>(std::lround(uniform(rng, 0.3, 1.0) * fps))));
    t = add_glances(t, t + span + uniform(rng, 7.5, 10), zones, rng, &current);
  }
  t = add_glances(t, seconds - 0.8, zones, rng, &current);
  for (Track* tr : {&gaze_yaw_, &gaze_pitch_, &yaw_, &pitch_, &roll_})
    tr->move(std::max(t, tr->end_time()), 0.4, 0);
  add_sway(1.0, rng);
  add_blinks(0.22, seconds, 0.0, rng);
  std::sort(black_.begin(), black_.end(),
            [](const Interval& a, const Interval& b) { return a.t0 < b.t0; });
  std::stable_sort(events_.begin(), events_.end(),
                   [](const SceneEvent& a, const SceneEvent& b) { return a.t0 < b.t0; });
}

SceneState Scenario::at(double t) const {
  if (!stare_.active() || t < stare_.t0 - stare_.ramp_in || t > stare_.t1 + stare_.ramp_out)
    return moving_at(t);
  // Within the stare and its ramps: the pose and eye angles between those frozen at t0 and
  // the scenario's own, weighted by w (0 = frozen); lids, hand and light go on.
  SceneState s = moving_at(t);
  const SceneState f = moving_at(stare_.t0);
  double w = 0;
  if (t < stare_.t0) w = 1 - min_jerk((t - (stare_.t0 - stare_.ramp_in)) / stare_.ramp_in);
  else if (t > stare_.t1) w = min_jerk((t - stare_.t1) / stare_.ramp_out);
  auto mix = [w](double frozen, double moving) { return w == 0 ? frozen : frozen + w * (moving - frozen); };
  s.head.yaw_deg = mix(f.head.yaw_deg, s.head.yaw_deg);
  s.head.pitch_deg = mix(f.head.pitch_deg, s.head.pitch_deg);
  s.head.roll_deg = mix(f.head.roll_deg, s.head.roll_deg);
  for (int i = 0; i < 3; ++i) s.head_t[i] = mix(f.head_t[i], s.head_t[i]);
  s.eye_yaw_deg = mix(f.eye_yaw_deg, s.eye_yaw_deg);
  s.eye_pitch_deg = mix(f.eye_pitch_deg, s.eye_pitch_deg);
  return s;
}

SceneState Scenario::moving_at(double t) const {
  SceneState s;
  const double fade = std::clamp((t - kFrontal) / 1.0, 0.0, 1.0);  // sway after the start
  s.head.yaw_deg = yaw_.at(t) + fade * sway_[3].at(t);
  s.head.pitch_deg = pitch_.at(t) + fade * sway_[4].at(t) + nod_pitch(closures_, t);
  s.head.roll_deg = roll_.at(t) + fade * sway_[5].at(t);
  s.head_t = cv::Vec3d(tx_.at(t) + fade * sway_[0].at(t), ty_.at(t) + fade * sway_[1].at(t),
                       tz_.at(t) + fade * sway_[2].at(t));
  if (gaze_driven_) {
    // The gaze holds its target while the head moves (vestibulo-ocular reflex): the eye-in-
    // head rotation is what is left between gaze and head, within the oculomotor range.
    const cv::Vec3d g = eye_direction_in_head(gaze_yaw_.at(t), gaze_pitch_.at(t));
    const cv::Vec3d in_head = rotation_from_ypr(s.head).t() * g;
    eye_angles_from_direction(in_head, &s.eye_yaw_deg, &s.eye_pitch_deg);
    s.eye_yaw_deg = std::clamp(s.eye_yaw_deg, -40.0, 40.0);
    s.eye_pitch_deg = std::clamp(s.eye_pitch_deg, -30.0, 30.0);
  } else {
    s.eye_yaw_deg = eye_yaw_.at(t);
    s.eye_pitch_deg = eye_pitch_.at(t);
  }
  double open = open_.at(t);
  if (droop_ > 0) {  // `drowsy`: the lid's open position sinks over the session
    const double u = std::clamp((t - kFrontal) / (duration_ - kFrontal), 0.0, 1.0);
    open = std::min(open, 1 - droop_ * u * u * (3 - 2 * u));
  }
  s.eye_open = std::clamp(
      open * (1 - std::max(blink_closure(blinks_, t), long_closure(closures_, t))), 0.0, 1.0);
  for (const auto& h : hands_) {
    if (t < h.t0 || t > h.t0 + h.duration + h.hold) continue;
    double u, rest = 0;  // rest: weight of the tremor while the hand rests
    if (h.hold <= 0) {
      u = min_jerk((t - h.t0) / h.duration);
    } else {
      // Up to `via` (u = 0.5) and to rest there, then on: two min-jerk halves.
      const double half = h.duration / 2, tt = t - h.t0;
      if (tt < half) {
        u = 0.5 * min_jerk(tt / half);
      } else if (tt < half + h.hold) {
        u = 0.5;
        rest = std::sin(M_PI * (tt - half) / h.hold);
      } else {
        u = 0.5 + 0.5 * min_jerk((tt - half - h.hold) / half);
      }
    }
    // Quadratic Bezier through `via` at u = 0.5.
    const cv::Vec3d ctrl = 2 * h.via - 0.5 * (h.from + h.to);
    s.hand = true;
    s.hand_t = (1 - u) * (1 - u) * h.from + 2 * u * (1 - u) * ctrl + u * u * h.to;
    if (rest > 0)  // a resting hand is never quite still
      s.hand_t += rest * cv::Vec3d(3 * std::sin(2 * M_PI * 0.6 * t) + std::sin(2 * M_PI * 5.1 * t),
                                   2 * std::sin(2 * M_PI * 0.45 * t + 1) +
                                       0.8 * std::sin(2 * M_PI * 4.3 * t),
                                   2 * std::sin(2 * M_PI * 0.3 * t + 2));
    s.hand_R = rotation_from_ypr({10 * std::sin(u * M_PI), 0, h.roll0 + (h.roll1 - h.roll0) * u});
  }
  for (const Interval& b : black_)
    if (t >= b.t0 && t < b.t1) s.black = true;
  s.ir_gain = ir_.at(t);
  s.sun_gain = sun_.at(t);
  s.expression.jaw_open = expression_scale_ * jaw_.at(t);
  s.expression.smile = expression_scale_ * smile_.at(t);
  s.expression.brow_raise = expression_scale_ * brow_.at(t);
  return s;
}

}  // namespace gazeflow
