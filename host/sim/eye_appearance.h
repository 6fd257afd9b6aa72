// How the simulator's eyes look and how their lids move: iris and pupil size and albedo, the
// lids' rest heights and how far they follow the eye's vertical rotation. Named variants
// give renderings with other eyes than the default one (docs/simulator.md "Eyes").
#pragma once
#include <string>
#include <vector>

#include "base/status.h"

namespace gazeflow {

struct EyeAppearance {
  // Albedos in [0, 1]. The limbus is the iris' outer ring (its albedo is a factor on the iris).
  float pupil_albedo = 0.03f;
  double iris_albedo = 0.33;
  double limbus_factor = 0.55;
  float sclera_albedo = 0.78f;
  float lash_factor = 0.3f;  // the lash line at the upper lid's edge, a factor on the skin
  double iris_radius_mm = 6.0;   // on the eyeball surface
  double pupil_radius_mm = 2.4;  // dilated: low light
  // Lid margins at the aperture's middle, height above / depth below the eye centre when
  // open and looking straight ahead.
  double upper_lid_mm = 5.5;
  double lower_lid_mm = 4.0;
  // Real lids follow the eye's vertical rotation: looking down the upper lid comes down with
  // the cornea (nearly one to one) and the lower lid drops less. Fractions of the pupil's
  // vertical displacement on the eyeball that each lid margin moves.
  double upper_follow = 1.0;
  double lower_follow = 0.5;
};

// The variant names, in help order: dark (the default), light (an iris brighter than the
// sclera's shadowed edge, as blue irises under near infrared, and a small pupil), hooded (a
// heavy upper lid that covers the iris' top and the pupil's on a look down, dark lashes).
const std::vector<std::string>& eye_appearance_names();
// The named variant, or an error naming the valid ones.
Status eye_appearance(const std::string& name, EyeAppearance* out);

}  // namespace gazeflow
