// TrackerOptions::Check.
#include "engine/pipeline/tracker_options.h"

namespace gazeflow {

Status TrackerOptions::Check() const {
  if (stereo_sizes.empty()) return Status::Error("stereo patch sizes must not be empty");
  if (!(view_weight_scale_deg >= 0)) return Status::Error("view_weight_scale_deg must be >= 0");
  if (search_radius_px < 1 || reacquire_radius_factor < 1 || grid_cells < 1 ||
      corners_per_cell < 1 || min_inliers < 4)
    return Status::Error("search radius, grid and inlier minimum must be positive");
  for (const Status& s : {textures.Check(), reregister.Check(), extension.Check(), ba.Check(), health.Check(), model.Check(),
                          pose.Check(), state.Check(), reacquisition.Check(), gaze.Check()})
    if (!s.ok()) return s;
  return Status::Ok();
}

}  // namespace gazeflow
