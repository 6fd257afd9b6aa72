// The named eye variants of the simulator.
#include "host/sim/eye_appearance.h"

namespace gazeflow {

const std::vector<std::string>& eye_appearance_names() {
  static const std::vector<std::string> names = {"dark", "light", "hooded"};
  return names;
}

Status eye_appearance(const std::string& name, EyeAppearance* out) {
  EyeAppearance a;
  if (name == "light") {
    // Under near-infrared light a blue or grey iris reflects more than the sclera's edge in
    // the lid's shadow: the contrast at the limbus is reversed and weak, and the pupil of a
    // lit cabin is small.
    a.iris_albedo = 0.62;
    a.limbus_factor = 0.75;
    a.sclera_albedo = 0.70f;
    a.pupil_albedo = 0.06f;
    a.pupil_radius_mm = 1.8;
    a.iris_radius_mm = 5.7;
    a.lash_factor = 0.45f;
  } else if (name == "hooded") {
    a.iris_albedo = 0.25;
    a.limbus_factor = 0.7;
    a.iris_radius_mm = 6.2;
    a.upper_lid_mm = 3.4;
    a.lower_lid_mm = 3.8;
    a.upper_follow = 1.3;
    a.lower_follow = 0.4;
    a.lash_factor = 0.18f;
  } else if (name != "dark") {
    std::string list;
    for (const auto& n : eye_appearance_names()) list += (list.empty() ? "" : ", ") + n;
    return Status::Error("unknown eye appearance '" + name + "' (" + list + ")");
  }
  *out = a;
  return Status::Ok();
}

}  // namespace gazeflow
