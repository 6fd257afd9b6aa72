// The rigid / deformable prior of a feature from where it sits in the detected face box
// (Viola-Jones boxes put the eyes at ~40 %, the nose tip at ~60 %, the mouth at ~78 % of
// their height): used when the model is built and extended, before any residual history.
#pragma once
#include <opencv2/core.hpp>

#include "engine/model/face_model.h"

namespace gazeflow {

struct FaceRegionPrior {
  // Eyes and brows: this band of the box height, except the nose bridge in the middle.
  double eye_band_top = 0.20, eye_band_bottom = 0.48;
  double nose_bridge_half_width = 0.12;  // of the box width, around its centre
  // Mouth, chin, lower cheeks: below this fraction of the box height.
  double lower_face_top = 0.64;
};

// The region of a pixel of the creation image inside the detected face box.
FeatureRegion region_in_face_box(const cv::Point2d& pixel, const cv::Rect& face_box,
                                 const FaceRegionPrior& prior = {});

// The model-frame height of the lower-face line: the box row lower_face_top back-projected
// at the model centre's depth (right camera, undistorted), minus the centre's height.
double lower_face_height_mm(const StereoRig& rig, const FaceModel& model, const cv::Rect& face_box,
                            const FaceRegionPrior& prior = {});

}  // namespace gazeflow
