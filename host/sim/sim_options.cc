// Validation of SimOptions.
#include "host/sim/sim_options.h"

#include <algorithm>
#include <cmath>

#include "host/sim/eye_appearance.h"

namespace gazeflow {

const std::vector<std::string>& sim_scenario_names() {
  static const std::vector<std::string> names = {"yaw_sweep", "pitch_roll", "driving", "night",
                                                 "fast",      "talking",    "pitch_wide",
                                                 "sweep_repeat", "drowsy"};
  return names;
}

const std::vector<std::string>& sim_long_scenario_names() {
  static const std::vector<std::string> names = {"soak"};
  return names;
}

Status SimOptions::Check() const {
  const auto& names = sim_scenario_names();
  const auto& long_names = sim_long_scenario_names();
  if (std::find(names.begin(), names.end(), scenario) == names.end() &&
      std::find(long_names.begin(), long_names.end(), scenario) == long_names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    return Status::Error("unknown scenario '" + scenario + "' (" + list + ")");
  }
  auto bad = [](const std::string& what) { return Status::Error(what); };
  if (!(seconds >= 0 && seconds <= 3600)) return bad("seconds must be in [0, 3600]");
  if (!(expressions >= 0 && expressions <= 2)) return bad("expression scale must be in [0, 2]");
  if (seconds > 0 && seconds < 1.5) return bad("seconds must be at least 1.5 (1 s frontal start)");
  if (width < 64 || height < 48 || width > 8192 || height > 8192)
    return bad("image size must be between 64x48 and 8192x8192");
  if (!(fps > 0 && fps <= 500)) return bad("fps must be in (0, 500]");
  if (!(focal_px > 10 && focal_px < 100000)) return bad("focal must be in (10, 100000) px");
  if (!(baseline_mm > 0 && baseline_mm < 2000)) return bad("baseline must be in (0, 2000) mm");
  if (!(convergence_deg >= 0 && convergence_deg < 60))
    return bad("convergence must be in [0, 60) degrees");
  if (!(std::abs(distortion_k1) <= 1)) return bad("distortion k1 must be in [-1, 1]");
  if (!(head_distance_mm >= 300 && head_distance_mm <= 3000))
    return bad("head distance must be in [300, 3000] mm");
  if (!(brightness >= 0 && brightness <= 250)) return bad("brightness must be in [0, 250]");
  if (!(noise >= 0 && noise <= 20)) return bad("noise scale must be in [0, 20]");
  if (!(exposure_ms >= 0 && exposure_ms <= 1000.0 / fps))
    return bad("exposure must be in [0, frame period] ms");
  if (!(aperture_mm >= 0 && aperture_mm <= 50)) return bad("aperture must be in [0, 50] mm");
  if (!(focus_mm >= 0 && focus_mm <= 100000)) return bad("focus distance must be >= 0 mm");
  EyeAppearance look;
  if (Status s = eye_appearance(eyes, &look); !s.ok()) return s;
  if (!(marker_radius_mm > 0 && marker_radius_mm < 50))
    return bad("marker radius must be in (0, 50) mm");
  return Status::Ok();
}

}  // namespace gazeflow
