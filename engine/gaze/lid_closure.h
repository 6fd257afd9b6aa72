// A driver's eyelid closure from the measured lid aperture: 0 open .. 1 shut, against the
// driver's own open and shut apertures learned online from the session (quantiles of what
// this eye has shown so far, per eye pitch since the lids follow the eye), not a constant of
// one face (docs/gaze.md "Lid closure").
#pragma once
#include <vector>

#include "base/status.h"
#include "engine/gaze/value_histogram.h"

namespace gazeflow {

struct LidClosureOptions {
  // The open aperture is this quantile of the apertures seen (a driver's eyes are open most
  // of the time, and the quantile stays there while the lids droop for a while).
  double open_quantile = 0.9;
  // The shut aperture (the lash band) is this quantile: blinks show it every few seconds.
  double shut_quantile = 0.02;
  // A shut quantile above this share of the open aperture is no closure seen yet: the shut
  // aperture is then taken as zero.
  double max_shut_share = 0.4;
  // Apertures seen before any closure is reported, and in an eye-pitch bin before its open
  // quantile counts in the line of open aperture against pitch (the upper lid follows the
  // eye down, so a look down narrows the open aperture; lid_closure.cc).
  int min_samples = 30;
  int min_bin_samples = 20;
  // The line holds this many bins beyond the pitches seen (a look further down than before).
  double extrapolate_bins = 2;
  // Eye-pitch bins of this width over +- max_pitch_deg.
  double bin_deg = 6;
  double max_pitch_deg = 30;
  // Histogram of apertures in iris radii: range and resolution (bounded memory, exact and
  // deterministic quantiles at that resolution).
  double max_aperture = 3;
  double resolution = 0.01;
  Status Check() const;
};

class LidClosure {
 public:
  explicit LidClosure(const LidClosureOptions& options = {});

  // One aperture measurement (in iris radii) at an eye pitch (NaN: unknown).
  void add(double aperture, double eye_pitch_deg);
  // The closure of `aperture` at that pitch, in [0, 1]; NaN before min_samples.
  double closure(double aperture, double eye_pitch_deg) const;
  int samples() const { return all_.total(); }
  // The open and shut apertures in use at that pitch (NaN before min_samples).
  double open_aperture(double eye_pitch_deg) const;
  double shut_aperture() const;

 private:
  int bin(double eye_pitch_deg) const;  // -1 outside or unknown

  LidClosureOptions options_;
  ValueHistogram all_;
  std::vector<ValueHistogram> by_pitch_;
};

}  // namespace gazeflow
