// Where the facial features sit in the head frame (mm; x right as seen by the camera, i.e. the
// subject's left; y down; the face looks towards -z) and the eyelid aperture shape, shared by
// the geometry (head_model), the photo alignment (face_photo), the shading and the
// expression weights (expression).
#pragma once
#include <cmath>

namespace gazeflow::face {

constexpr double kEyeX = 32;          // half the interpupillary distance
constexpr double kEyeY = -10;         // eye level
constexpr double kEyeballRadius = 12;
constexpr double kIrisRadius = 6.0;   // on the eyeball surface
constexpr double kPupilRadius = 2.4;  // dilated: low light (§1.5)
constexpr double kApertureHalfWidth = 14;
constexpr double kUpperLid = 5.5;     // upper lid height above the eye centre when open
constexpr double kLowerLid = 4.0;     // lower lid depth below the eye centre
constexpr double kBrowX = 29;         // brow centres
constexpr double kBrowY = -27;
constexpr double kNoseTipY = 23;
constexpr double kCheekX = 44, kCheekY = 14;  // cheek centres, below the cheekbones
constexpr double kMouthY = 50;        // mouth line
constexpr double kMouthCornerX = 22;
constexpr double kChinY = 96;

// Lid curves at eye-local dx (head-frame mm from the eye centre), y down: the aperture is
// upper_lid(dx, open) < dy < lower_lid(dx). The upper lid comes down to meet the lower one.
// `lower` and `upper` are the margins' distances from the eye centre at dx = 0 (the
// simulator's eye variants and the lids following the eye move them).
inline double lower_lid(double dx, double lower = kLowerLid) {
  const double t = dx / kApertureHalfWidth;
  return t * t >= 1 ? 0.0 : lower * std::pow(1 - t * t, 0.8);
}
inline double upper_lid_open(double dx, double upper = kUpperLid) {
  const double t = dx / kApertureHalfWidth;
  return t * t >= 1 ? 0.0 : -upper * std::pow(1 - t * t, 0.7);
}
inline double upper_lid(double dx, double open, double upper = kUpperLid,
                        double lower = kLowerLid) {
  const double lo = lower_lid(dx, lower);
  return lo - (lo - upper_lid_open(dx, upper)) * open;
}

}  // namespace gazeflow::face
