// Smooth motion primitives for the scenarios: minimum-jerk moves between held values,
// sums of sinusoids for sway, eye blinks.
#pragma once
#include <vector>

namespace gazeflow {

// Minimum-jerk profile 10u^3 - 15u^4 + 6u^5 on [0, 1]; peak speed 1.875 x mean speed.
double min_jerk(double u);

// A value held between minimum-jerk moves. Moves are added in time order and must not
// overlap (a move starting before the previous one ends starts at the previous end).
class Track {
 public:
  explicit Track(double initial = 0) : initial_(initial) {}
  void move(double t0, double duration, double value);
  // Moves with a duration giving the peak speed `peak_speed` (units per second).
  void move_at_speed(double t0, double peak_speed, double value);
  double at(double t) const;
  double end_value() const { return segs_.empty() ? initial_ : segs_.back().v1; }
  double end_time() const { return segs_.empty() ? 0 : segs_.back().t1; }

 private:
  struct Seg {
    double t0, t1, v0, v1;
  };
  double initial_;
  std::vector<Seg> segs_;
};

// Sum of sinusoids a * sin(2 pi f t + phase).
class Wobble {
 public:
  void add(double amplitude, double freq_hz, double phase) { terms_.push_back({amplitude, freq_hz, phase}); }
  double at(double t) const;

 private:
  struct Term {
    double a, f, p;
  };
  std::vector<Term> terms_;
};

struct Blink {
  double t0 = 0, duration = 0.25, depth = 1;  // depth 1 = the lids meet
};
// Lid closure in [0, 1] at t: a fast closing (35 %) then a slower opening.
double blink_closure(const std::vector<Blink>& blinks, double t);

// A drowsy driver's long closure (a microsleep, or sleep when it lasts): the lids close in
// `closing` s, stay shut `hold` s and open in `opening` s. Meanwhile the head may sink by
// `nod_deg` of pitch (the chin drops slowly while asleep) and jerks back as the eyes open.
struct Closure {
  double t0 = 0, closing = 0.3, hold = 1.5, opening = 0.4;
  double nod_deg = 0;
  double end() const { return t0 + closing + hold + opening; }
};
// Lid closure in [0, 1] at t over all closures.
double long_closure(const std::vector<Closure>& closures, double t);
// Extra head pitch (degrees, positive = down) at t from the closures' nods: a slow sink over
// the hold, back in the first 60 % of the opening.
double nod_pitch(const std::vector<Closure>& closures, double t);

}  // namespace gazeflow
