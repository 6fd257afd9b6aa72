// The direction a feature is seen from: unit vector from a model point towards a camera
// centre, in the model frame. Textures are compared by it (§5.2: the view-point angle).
#pragma once
#include <opencv2/core.hpp>

#include "engine/geometry/projection.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/pose/pose.h"

namespace gazeflow {

cv::Vec3d view_direction(const StereoRig& rig, const cv::Vec3d& X_model, Camera camera,
                         const Pose& right_from_model);

// Angle between two unit directions, degrees.
double angle_between_deg(const cv::Vec3d& a, const cv::Vec3d& b);

}  // namespace gazeflow
