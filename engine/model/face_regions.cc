// Face-box region prior.
#include "engine/model/face_regions.h"

#include <cmath>

#include "engine/geometry/projection.h"

namespace gazeflow {

FeatureRegion region_in_face_box(const cv::Point2d& p, const cv::Rect& box,
                                 const FaceRegionPrior& prior) {
  if (box.width <= 0 || box.height <= 0) return FeatureRegion::kRigid;
  const double u = (p.x - box.x) / box.width, v = (p.y - box.y) / box.height;
  if (v >= prior.lower_face_top) return FeatureRegion::kDeformable;
  if (v >= prior.eye_band_top && v <= prior.eye_band_bottom &&
      std::abs(u - 0.5) > prior.nose_bridge_half_width)
    return FeatureRegion::kDeformable;
  return FeatureRegion::kRigid;
}

double lower_face_height_mm(const StereoRig& rig, const FaceModel& model, const cv::Rect& box,
                            const FaceRegionPrior& prior) {
  const double row = box.y + prior.lower_face_top * box.height;
  const cv::Point2d centre_px(box.x + box.width / 2.0, row);
  const cv::Vec3d X = backproject(rig, Camera::kRight, centre_px, model.centre_in_cam[2]);
  return X[1] - model.centre_in_cam[1];
}

}  // namespace gazeflow
