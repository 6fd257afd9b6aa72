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

  bool is_road(const std::string& zone) const;
  Status Check() const;
};

}  // namespace gazeflow
