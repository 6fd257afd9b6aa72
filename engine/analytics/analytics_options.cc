// AnalyticsOptions::Check and the road-zone test.
#include "engine/analytics/analytics_options.h"

#include <algorithm>
#include <cmath>

namespace gazeflow {

bool AnalyticsOptions::is_road(const std::string& zone) const {
  return std::find(road_zones.begin(), road_zones.end(), zone) != road_zones.end();
}

Status AnalyticsOptions::Check() const {
  if (road_zones.empty()) return Status::Error("road_zones must not be empty");
  for (const std::string& z : road_zones)
    if (z.empty()) return Status::Error("road_zones must not contain an empty name");
  if (!is_road(road_centre_zone))
    return Status::Error("road_centre_zone '" + road_centre_zone + "' is not one of road_zones");
  // Written as !(x > 0) so that NaN fails too.
  struct Positive {
    const char* name;
    double value;
  };
  for (const Positive& p : {Positive{"prc_window_s", prc_window_s},
                            Positive{"off_road_glance_s", off_road_glance_s},
                            Positive{"time_sharing_s", time_sharing_s},
                            Positive{"time_sharing_window_s", time_sharing_window_s},
                            Positive{"long_distraction_s", long_distraction_s},
                            Positive{"eyes_closed_s", eyes_closed_s}})
    if (!(p.value > 0) || !std::isfinite(p.value))
      return Status::Error(std::string(p.name) + " must be a positive number of seconds");
  if (!(glance_gap_s >= 0) || !std::isfinite(glance_gap_s))
    return Status::Error("glance_gap_s must be >= 0 seconds");
  if (time_sharing_s > time_sharing_window_s)
    return Status::Error("time_sharing_s must not exceed time_sharing_window_s");
  if (!(prc_low >= 0 && prc_low <= 1) || !(prc_high >= 0 && prc_high <= 1))
    return Status::Error("prc_low and prc_high must be fractions in [0, 1]");
  if (prc_low > prc_high) return Status::Error("prc_low must not exceed prc_high");
  if (!(prc_min_coverage > 0 && prc_min_coverage <= 1))
    return Status::Error("prc_min_coverage must be in (0, 1]");
  if (!(closed_below > 0 && closed_below <= 1))
    return Status::Error("closed_below must be in (0, 1]");
  return CheckFatigue();
}

Status AnalyticsOptions::CheckFatigue() const {
  struct Positive {
    const char* name;
    double value;
  };
  for (const Positive& p : {Positive{"perclos_window_s", perclos_window_s},
                            Positive{"long_blink_s", long_blink_s},
                            Positive{"microsleep_s", microsleep_s},
                            Positive{"sleep_s", sleep_s},
                            Positive{"nod_drop_deg", nod_drop_deg},
                            Positive{"nod_baseline_s", nod_baseline_s},
                            Positive{"unresponsive_s", unresponsive_s},
                            Positive{"still_head_deg", still_head_deg},
                            Positive{"still_eye_deg", still_eye_deg},
                            Positive{"lost_drop_deg", lost_drop_deg},
                            Positive{"lost_drop_s", lost_drop_s}})
    if (!(p.value > 0) || !std::isfinite(p.value))
      return Status::Error(std::string(p.name) + " must be a positive number");
  struct NonNegative {
    const char* name;
    double value;
  };
  for (const NonNegative& p : {NonNegative{"closure_gap_s", closure_gap_s},
                               NonNegative{"still_smooth_s", still_smooth_s},
                               NonNegative{"drowsy_hold_s", drowsy_hold_s}})
    if (!(p.value >= 0) || !std::isfinite(p.value))
      return Status::Error(std::string(p.name) + " must be >= 0");
  if (!(perclos_min_coverage > 0 && perclos_min_coverage <= 1))
    return Status::Error("perclos_min_coverage must be in (0, 1]");
  if (!(perclos_high >= 0 && perclos_high <= 1))
    return Status::Error("perclos_high must be a fraction in [0, 1]");
  if (!(open_below > 0 && open_below < closed_at && closed_at <= shut_at && shut_at <= 1))
    return Status::Error("closure levels must satisfy 0 < open_below < closed_at <= shut_at <= 1");
  if (!(closure_bridge_above >= open_below && closure_bridge_above <= closed_at))
    return Status::Error("closure_bridge_above must lie in [open_below, closed_at]");
  if (!(long_blink_s < microsleep_s))
    return Status::Error("long_blink_s must be shorter than microsleep_s");
  if (!(microsleep_s < sleep_s)) return Status::Error("microsleep_s must be shorter than sleep_s");
  if (!(closure_gap_s < microsleep_s))
    return Status::Error("closure_gap_s must be shorter than microsleep_s");
  if (!(nod_closed_share > 0 && nod_closed_share <= 1))
    return Status::Error("nod_closed_share must be in (0, 1]");
  if (unresponsive_levels < 1) return Status::Error("unresponsive_levels must be >= 1");
  if (!(still_smooth_s < unresponsive_s))
    return Status::Error("still_smooth_s must be shorter than unresponsive_s");
  return Status::Ok();
}

}  // namespace gazeflow
