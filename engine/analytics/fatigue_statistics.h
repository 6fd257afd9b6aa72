// Fatigue statistics of a session or task interval: PERCLOS, blink parameters, microsleeps,
// sleeps, nods and unresponsive episodes, per session minute (docs/analytics.md "Fatigue").
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "engine/analytics/closure_episodes.h"

namespace gazeflow {

// Blinks: closure episodes shorter than microsleep_s (Caffier et al. 2003 parameters).
struct BlinkParameters {
  int count = 0;
  double rate_per_min = NAN;     // per minute of the interval
  double duration_mean_s = NAN;  // closed-run duration (closure >= closed_at)
  double duration_p90_s = NAN;   // 90th percentile, linear between order statistics
  double closing_mean_s = NAN, reopening_mean_s = NAN;  // over the blinks measured
  double avr_mean_s = NAN;       // amplitude-velocity ratio, over the blinks measured
  double long_share = NAN;       // share of blinks lasting long_blink_s or more
};

// One minute of the session, counted from its first frame (the last one may be partial).
struct FatigueMinute {
  int minute = 0;  // 0 = the session's first minute
  int blinks = 0;  // blinks starting in it
  double blink_rate_per_min = NAN;
  double blink_duration_mean_s = NAN;
  double long_blink_share = NAN;
  double perclos = NAN;  // P80 over the minute's frames with a known closure
};

// A microsleep, sleep, nod or unresponsive event with the head's motion meanwhile.
struct FatigueEpisode {
  std::string kind;  // event_kind::kMicrosleep, kSleep, kNod or kUnresponsive
  int start_frame = 0, end_frame = 0;
  double start_s = 0, end_s = 0;
  double value = NAN;  // the event's value: seconds, or degrees for a nod
  // Highest head pitch minus the pitch at the start: for a nod its peak drop below the
  // baseline; NaN for unresponsive or without a pose.
  double head_drop_deg = NAN;
};

struct FatigueStatistics {
  int frames = 0, closure_known_frames = 0;
  double perclos = NAN;       // P80: share of known-closure frames with closure >= 0.8
  double perclos_p70 = NAN;   // share with closure >= 0.7
  double closure_mean = NAN;  // EM: mean closure of the known frames
  double perclos_window_max = NAN;  // highest judged windowed P80 (NaN if none was judged)
  BlinkParameters blinks;
  int microsleeps = 0, sleeps = 0, nods = 0, unresponsive = 0;  // completed events
  double closed_max_s = 0;             // longest closure episode (the open one included)
  std::vector<FatigueMinute> minutes;  // session only (empty per task)
  std::vector<FatigueEpisode> episodes;  // completed, in completion order; session only
};

// The parameters of `blinks` over an interval of `minutes` (rate NaN when it is 0).
BlinkParameters blink_parameters(const std::vector<const ClosureEpisode*>& blinks,
                                 double minutes, double long_blink_s);

}  // namespace gazeflow
