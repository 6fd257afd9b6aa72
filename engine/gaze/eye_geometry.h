// Eye direction from a pupil seen in one camera (§6.1.4-6.1.5, eq. 6.6-6.12): the pupil's
// image ray meets the eyeball sphere of ocular radius r whose front, at model creation, was
// the stored pupil X_e and which then looked along V0.
//
// The thesis linearises this: the pupil's image displacement from its model projection
// (eq. 6.6-6.7), scaled to mm at the eye's depth and undone for the face's yaw/pitch
// foreshortening (eq. 6.8-6.10), is r sin(e) (eq. 6.11-6.12). Intersecting the ray with the
// sphere is the same model without the small-angle and frontal-camera approximations, so it
// holds for the left camera (15 deg off axis) and for turned heads alike.
#pragma once
#include <opencv2/core.hpp>

#include "engine/geometry/projection.h"
#include "engine/geometry/stereo_rig.h"
#include "engine/pose/pose.h"

namespace gazeflow {

// One pupil observation, everything in the right camera frame at the current pose.
struct EyeRay {
  cv::Vec3d origin{0, 0, 0};  // camera centre
  cv::Vec3d dir{0, 0, 1};     // unit ray through the measured pupil centre
  cv::Vec3d pupil0{0, 0, 0};  // R X_e + T: where the pupil is with the eye at rest (eq. 6.8)
  cv::Vec3d v0{0, 0, -1};     // R V0: the eye's rest direction
};

EyeRay make_eye_ray(const StereoRig& rig, Camera camera, const Pose& right_from_model,
                    const cv::Vec3d& pupil_model, const cv::Vec3d& v0_model,
                    const cv::Point2d& pupil_px);

// Unit gaze direction of the eye (right camera frame) for ocular radius r: the near
// intersection of the ray with the sphere centred at pupil0 - r v0; where noise makes the
// ray miss the sphere, the sphere point nearest to the ray.
cv::Vec3d eye_direction(const EyeRay& ray, double radius_mm);

// Centre of the eyeball for ocular radius r, model frame.
inline cv::Vec3d eyeball_centre(const cv::Vec3d& pupil_model, const cv::Vec3d& v0_model,
                                double radius_mm) {
  return pupil_model - radius_mm * v0_model;
}

// Eye yaw/pitch (degrees, docs/formats.md convention applied to the eye) of a head-frame
// direction measured from the rest direction V0 (model frame, in its x-z plane).
void eye_angles_from_rest(const cv::Vec3d& dir_model, const cv::Vec3d& v0_model,
                          double* eye_yaw_deg, double* eye_pitch_deg);

}  // namespace gazeflow
