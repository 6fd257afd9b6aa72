// GazeOptions::Check.
#include "engine/gaze/gaze_options.h"

#include <cmath>

namespace gazeflow {

Status GazeOptions::Check() const {
  if (!enabled) return Status::Ok();
  if (eye_sizes.empty() || eye_sizes.size() > 4)
    return Status::Error("gaze: eye_sizes needs 1 to 4 sizes");
  for (size_t i = 0; i < eye_sizes.size(); ++i)
    if (eye_sizes[i] < 5 || eye_sizes[i] % 2 == 0 || (i && eye_sizes[i] <= eye_sizes[i - 1]))
      return Status::Error("gaze: eye_sizes must be odd, >= 5 and ascending");
  if (!(eye_threshold > -1 && eye_threshold < 1))
    return Status::Error("gaze: eye_threshold must lie in (-1, 1)");
  if (!(window_width > 0 && window_height > 0 && pupil_fraction > 0 && pupil_fraction <= 1 &&
        glint > 0 && max_pupil_offset > 0) ||
      pupil_passes < 1)
    return Status::Error("gaze: eye window fractions must be positive, pupil_passes >= 1");
  if (!(closed_fraction >= 0 && closed_fraction < 1))
    return Status::Error("gaze: closed_fraction must lie in [0, 1)");
  if (!(max_eye_angle_deg > 0 && max_eye_angle_deg < 90) || !(consistency_deg > 0))
    return Status::Error("gaze: max_eye_angle_deg and consistency_deg out of range");
  if (!(max_view_angle_deg > 0 && max_view_angle_deg < 90) || !(head_only_yaw_deg >= 0) || !(max_hold_s >= 0) ||
      !(head_zone_max_deg > 0))
    return Status::Error("gaze: view and head-only angles out of range");
  if (!(iris_radius_mm > 1 && iris_radius_mm < 15) || iris_passes < 1 ||
      !(iris.min_radius > 0 && iris.max_radius > iris.min_radius) ||
      !(iris.ray_step_deg >= 1 && iris.side_span_deg >= 0 && iris.side_span_deg < 90) ||
      !(iris.radius_tolerance > 0 && iris.radius_tolerance < 1) || !(iris.inlier_px > 0) ||
      iris.min_inliers < 3 || iris.min_side_inliers < 0 || !(iris_agreement >= 0) ||
      !(iris_open > closed_fraction && iris_open <= 1))
    return Status::Error("gaze: iris fit options out of range");
  if (!(lids.half_width > 0 && lids.half_height > lids.core_half_height && lids.core_half_height > 0 &&
        lids.margin_reach > 0 && lids.lower_reach > 0 && lids.edge_clearance_px >= 0 && lids.band_end_fraction > 0 &&
        lids.band_end_fraction < 1 && lids.skin_rows > 0 && lids.thin_band > 0 && lids.min_step >= 0 &&
        lids.smooth_sigma_px > 0))
    return Status::Error("gaze: lid aperture options out of range");
  if (lower_lid_min_samples < 1) return Status::Error("gaze: lower_lid_min_samples must be >= 1");
  if (Status s = closure.Check(); !s.ok()) return Status::Error("gaze: " + s.message());
  for (const Zone& z : zones)
    if (z.name.empty() || !(z.radius_deg > 0) || !std::isfinite(z.center[0]) ||
        !std::isfinite(z.center[1]) || !std::isfinite(z.center[2]))
      return Status::Error("gaze: zone '" + z.name + "' needs a name, a finite centre and a radius > 0");
  return ocular.Check();
}

}  // namespace gazeflow
