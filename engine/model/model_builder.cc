// Initial model formation (§4.2.1-4.2.2, eq. 4.13-4.20).
#include "engine/model/model_builder.h"

#include <cmath>
#include <string>

#include "engine/geometry/projection.h"

namespace gazeflow {
namespace {

Status check_patch(const cv::Mat& patch, int index, const char* which, int side) {
  const std::string where = "model builder: candidate " + std::to_string(index) + " " + which;
  if (patch.empty()) return Status::Error(where + " is empty");
  if (patch.type() != CV_8UC1 || patch.rows != patch.cols)
    return Status::Error(where + " must be a square CV_8UC1 patch, got " +
                         std::to_string(patch.cols) + "x" + std::to_string(patch.rows) + " type " +
                         std::to_string(patch.type()));
  if (patch.rows != side)
    return Status::Error(where + " is " + std::to_string(patch.rows) +
                         " px wide, candidate 0's is " + std::to_string(side));
  return Status::Ok();
}

// V0 (§4.2.2): from m_o towards the midpoint of the camera centres, in the x-z plane.
cv::Vec3d view_vector(const StereoRig& rig, const cv::Vec3d& centre) {
  const cv::Vec3d rig_centre =
      0.5 * (camera_centre(rig, Camera::kRight) + camera_centre(rig, Camera::kLeft));
  cv::Vec3d v = rig_centre - centre;
  v[1] = 0;
  const double n = cv::norm(v);
  return n > 1e-9 ? v / n : cv::Vec3d(0, 0, -1);
}

}  // namespace

Status ModelBuilderOptions::Check() const {
  if (Status s = cylinder.Check(); !s.ok()) return s;
  if (!(max_reprojection_px > 0))
    return Status::Error("model builder: max_reprojection_px must be > 0");
  if (!(min_axis_distance_mm >= 0 && max_axis_distance_mm > min_axis_distance_mm))
    return Status::Error("model builder: need 0 <= min_axis_distance_mm < max_axis_distance_mm");
  if (!(occlusion_half_range_deg > 0 && occlusion_half_range_deg <= 180))
    return Status::Error("model builder: occlusion_half_range_deg must be in (0, 180]");
  if (min_features < 1) return Status::Error("model builder: min_features must be >= 1");
  return Status::Ok();
}

Status build_face_model(const StereoRig& rig, std::span<const ModelCandidate> candidates, int frame,
                        const ModelBuilderOptions& options, std::mt19937& rng, FaceModel* model,
                        ModelBuildReport* report) {
  ModelBuildReport local;
  ModelBuildReport& rep = report ? *report : local;
  rep = {};
  if (Status s = options.Check(); !s.ok()) return s;
  const int n = static_cast<int>(candidates.size());
  if (n < options.min_features)
    return Status::Error("model builder: " + std::to_string(n) + " candidates, need at least " +
                         std::to_string(options.min_features));
  const int side = candidates[0].right_patch.rows;
  for (int i = 0; i < n; ++i) {
    if (Status s = check_patch(candidates[i].right_patch, i, "right_patch", side); !s.ok())
      return s;
    if (Status s = check_patch(candidates[i].left_patch, i, "left_patch", side); !s.ok()) return s;
  }

  // False matches first: they must not vote in the cylinder fit.
  rep.fate.assign(n, CandidateFate::kKept);
  rep.feature_id.assign(n, -1);
  std::vector<int> fitted;
  std::vector<cv::Vec3d> points;
  for (int i = 0; i < n; ++i) {
    const double e = candidates[i].reprojection_px;
    if (!(e <= options.max_reprojection_px)) {
      rep.fate[i] = CandidateFate::kReprojection;
      continue;
    }
    fitted.push_back(i);
    points.push_back(candidates[i].X_right);
  }
  rep.n_fitted = static_cast<int>(fitted.size());
  if (rep.n_fitted < options.min_features)
    return Status::Error("model builder: " + std::to_string(rep.n_fitted) +
                         " candidates reproject within " +
                         std::to_string(options.max_reprojection_px) + " px, need at least " +
                         std::to_string(options.min_features));

  // §4.2.1, eq. 4.13-4.16.
  if (Status s = fit_vertical_cylinder(points, options.cylinder, rng, &rep.cylinder); !s.ok())
    return Status::Error("model builder: " + s.message());
  const Cylinder& cyl = rep.cylinder.cylinder;

  // §4.2.1 distance filter on every fitted candidate: cylinder outliers such as the nose
  // stay when they lie 50-120 mm from the axis; background and stray matches do not.
  std::vector<int> kept;
  double sum_y = 0;
  for (int i : fitted) {
    const double d = cyl.axis_distance(candidates[i].X_right);
    if (!(d > options.min_axis_distance_mm && d < options.max_axis_distance_mm)) {
      rep.fate[i] = CandidateFate::kAxisDistance;
      continue;
    }
    kept.push_back(i);
    sum_y += candidates[i].X_right[1];
  }
  rep.n_kept = static_cast<int>(kept.size());
  if (rep.n_kept < options.min_features)
    return Status::Error("model builder: " + std::to_string(rep.n_kept) + " points within " +
                         std::to_string(options.min_axis_distance_mm) + "-" +
                         std::to_string(options.max_axis_distance_mm) +
                         " mm of the cylinder axis, need at least " +
                         std::to_string(options.min_features));

  FaceModel m;
  m.init_frame = frame;
  m.cylinder = cyl;
  m.centre_in_cam = {cyl.x_mm, sum_y / rep.n_kept, cyl.z_mm};  // eq. 4.17
  m.view_vector = view_vector(rig, m.centre_in_cam);
  m.occlusion_half_range_deg = options.occlusion_half_range_deg;

  Keyframe key;
  key.frame = frame;
  key.right_from_model = m.initial_pose();
  const int key_id = m.add_keyframe(std::move(key));
  Keyframe& k0 = m.keyframes.back();
  for (int i : kept) {
    const ModelCandidate& c = candidates[i];
    Feature f;
    f.position = c.X_right - m.centre_in_cam;  // eq. 4.18
    f.azimuth_deg = m.azimuth_deg(f.position);
    f.limits = m.occlusion_limits(f.position);
    f.provenance = {FeatureOrigin::kInitialModel, frame, key_id};
    // Eq. 4.19: one texture per camera, captured at the creation pose (rotation 0).
    Texture tr;
    tr.patch = c.right_patch.clone();
    tr.camera = Camera::kRight;
    tr.frame = frame;
    tr.right_from_model = m.initial_pose();
    Texture tl = tr;
    tl.patch = c.left_patch.clone();
    tl.camera = Camera::kLeft;
    f.cluster = {std::move(tr), std::move(tl)};
    const int id = m.add_feature(std::move(f));
    rep.feature_id[i] = id;
    k0.observations.push_back({id, Camera::kRight, c.right_px});
    k0.observations.push_back({id, Camera::kLeft, c.left_px});
  }
  *model = std::move(m);
  return Status::Ok();
}

}  // namespace gazeflow
