// Zone roles and thresholds of the distraction analytics (docs/analytics.md): which zones are
// the road, the PRC window, the glance gap and the event thresholds.
#pragma once
#include <string>
#include <vector>

#include "base/status.h"

namespace gazeflow {

struct AnalyticsOptions {
  // Zones that count as eyes on the road; every other zone is eyes off road.
  std::vector<std::string> road_zones{"road_center", "road_left", "road_right"};
  // The road-centre area of PRC (Victor 2005); one of road_zones.
  std::string road_centre_zone = "road_center";
  double prc_window_s = 60;       // sliding PRC window
  double prc_low = 0.20;          // sliding PRC below this: visual distraction (event prc_low)
  double prc_high = 0.90;         // sliding PRC above this: vacant stare (event prc_high)
  // A window is judged once the session spans prc_window_s and at least this fraction of the
  // window's frames is valid.
  double prc_min_coverage = 0.5;
  // Invalid or zone-less frames up to this long between two samples of the same zone stay in
  // the glance (a blink, a dropped frame); longer runs end it.
  double glance_gap_s = 0.3;
  double off_road_glance_s = 2.0;       // one eyes-off-road glance this long: off_road_glance
  double time_sharing_s = 10.0;         // eyes-off-road time this long within ...
  double time_sharing_window_s = 30.0;  // ... this trailing window: visual_time_sharing
  double long_distraction_s = 3.0;      // continuous eyes off road this long: long_distraction
  double closed_below = 0.3;            // eye_open below this: eyes closed (a blink run)
  double eyes_closed_s = 1.0;           // a closure this long: eyes_closed (drowsiness)

  // Fatigue, from GazeSample::closure and the head and eye angles (docs/analytics.md
  // "Fatigue").
  // PERCLOS window (Wierwille et al. 1994; Dinges & Grace 1998 judged P80 over minutes):
  // judged once the session spans it and this share of its frames has a known closure.
  // The fatigue measures (docs/analytics.md "Fatigue"); off: distraction only, the driver
  // state alert, distracted or unknown, and no fatigue events or statistics.
  bool fatigue = true;
  double perclos_window_s = 60;
  double perclos_min_coverage = 0.5;
  double perclos_high = 0.15;  // windowed P80 above this: perclos_high (Wierwille's 15 %)
  // Lid closure levels: a closure episode is a run of closure >= closed_at (0.7, the same
  // lids as eye_open < closed_below; 0.5 would take a squint for a closure); its shape is
  // measured from the last frame below open_below before it to the first at shut_at and
  // back (Caffier et al. 2003 closing and reopening times).
  double closed_at = 0.7;
  double open_below = 0.2;
  double shut_at = 0.8;
  // Unknown closure (one eye hidden, a dropped frame) up to this long inside a closure
  // episode is bridged; longer ends the episode at its last closed frame. So is a dip below
  // closed_at as short that stays at or above closure_bridge_above: the lids did not open
  // (a noisy frame while the head nods), where a real reopening between two blinks goes
  // near open.
  double closure_gap_s = 0.2;
  double closure_bridge_above = 0.4;
  double long_blink_s = 0.5;  // a blink this long is a long blink (Caffier et al. 2003)
  double microsleep_s = 1.0;  // a closure this long is a microsleep, not a blink ...
  double sleep_s = 3.0;       // ... and this long a sleep
  // Nod: the head pitches down this far below its baseline (the median pitch of the last
  // nod_baseline_s of eyes-open frames) with the eyes closed for at least nod_closed_share
  // of the frames it is that far down, and comes back.
  double nod_drop_deg = 10;
  double nod_baseline_s = 3;
  double nod_closed_share = 0.5;
  // Unresponsive: no head or eye movement, eyes closed with the head down, or the face lost
  // after the head dropped, for this long; the onset repeats at 2x .. unresponsive_levels x.
  double unresponsive_s = 3;
  int unresponsive_levels = 3;
  // Stillness: over the trailing unresponsive_s, the head angles (each averaged over the
  // trailing still_smooth_s) span at most still_head_deg and the eye angles at most
  // still_eye_deg. The averaging and the bounds sit above the tracker's noise (head about
  // 0.3 deg, estimated eye angles 1-2 deg frame to frame), so noise alone does not read as
  // movement; a simulated alert driver's head still drifts about 2 deg in 3 s.
  double still_head_deg = 1.0;
  double still_eye_deg = 4.0;
  double still_smooth_s = 0.2;
  // Face lost after the head pitched down at least lost_drop_deg over the last lost_drop_s.
  double lost_drop_deg = 3.0;
  double lost_drop_s = 0.5;
  double drowsy_hold_s = 60;  // drowsy for this long after a microsleep, sleep or nod

  bool is_road(const std::string& zone) const;
  Status Check() const;  // every option, the fatigue ones included

 private:
  Status CheckFatigue() const;
};

}  // namespace gazeflow
