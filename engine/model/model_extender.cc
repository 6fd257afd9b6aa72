// §5.4.1 model extension: search region from the model cylinder, grid Harris, multisize
// stereo matching, face-shape filter, model coordinates through the current pose.
#include "engine/model/model_extender.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/geometry/epipolar.h"
#include "engine/geometry/projection.h"
#include "engine/geometry/rotation.h"
#include "engine/geometry/triangulation.h"
#include "engine/match/grid_corners.h"
#include "engine/match/patch.h"
#include "engine/track/patch_warp.h"
#include "engine/track/view_direction.h"

namespace gazeflow {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Unit outward direction of azimuth a (deg) around the model axis: V0 turned so that a
// point there has FaceModel::azimuth_deg == a.
cv::Vec3d azimuth_direction(const FaceModel& m, double a_deg) {
  return rotation_from_ypr({-a_deg, 0, 0}) * m.view_vector;
}

struct Region {
  std::vector<cv::Point> hull[2];  // [camera] convex hull of the facing cylinder surface
  cv::Rect box[2];
  bool empty() const { return hull[0].size() < 3 || hull[1].size() < 3; }
};

// The model cylinder's surface that faces the right camera at `pose`, projected into both
// images: the "predefined search area" of §5.4.1, following the head.
Region search_region(const StereoRig& rig, const FaceModel& m, const Pose& pose,
                     const ModelExtensionOptions& o) {
  double y_min = 1e9, y_max = -1e9;
  for (const Feature& f : m.features) {
    y_min = std::min(y_min, f.position[1]);
    y_max = std::max(y_max, f.position[1]);
  }
  Region region;
  if (m.features.empty()) return region;
  y_min -= o.height_margin_mm;
  y_max += o.height_margin_mm;
  const double r = m.cylinder.radius_mm > 0 ? m.cylinder.radius_mm : 75;
  const double cos_view = std::cos(o.max_view_angle_deg * kDeg);
  std::vector<cv::Point2f> px[2];
  for (double a = -180; a < 180; a += 5) {
    const cv::Vec3d n = azimuth_direction(m, a);
    for (double y = y_min; y <= y_max + 1e-9; y += (y_max - y_min) / 8) {
      const cv::Vec3d X = r * n + cv::Vec3d(0, y, 0);
      if (n.dot(view_direction(rig, X, Camera::kRight, pose)) < cos_view) continue;
      for (int c = 0; c < 2; ++c) {
        cv::Point2d p;
        if (project(rig, static_cast<Camera>(c), pose.apply(X), &p)) px[c].emplace_back(p);
      }
    }
  }
  const cv::Rect image(0, 0, rig.image_width, rig.image_height);
  for (int c = 0; c < 2; ++c) {
    if (px[c].size() < 3) return Region{};
    std::vector<cv::Point> pts;
    for (const auto& p : px[c]) pts.emplace_back(cvRound(p.x), cvRound(p.y));
    cv::convexHull(pts, region.hull[c]);
    region.box[c] = cv::boundingRect(region.hull[c]) & image;
  }
  return region;
}

// Where the right camera's ray through `pixel` meets the model cylinder first (model frame),
// and the cylinder's outward normal there: the surface a new feature's textures show.
bool cylinder_point(const StereoRig& rig, const Pose& pose, double radius, const cv::Point2d& pixel,
                    cv::Vec3d* X, cv::Vec3d* normal) {
  const cv::Point2d n = undistort_to_normalized(rig.right, pixel);
  const cv::Vec3d o = pose.R.t() * (-pose.t), d = pose.R.t() * cv::Vec3d(n.x, n.y, 1);
  // |(o + s d)_xz| = radius
  const double a = d[0] * d[0] + d[2] * d[2], b = 2 * (o[0] * d[0] + o[2] * d[2]),
               c = o[0] * o[0] + o[2] * o[2] - radius * radius;
  const double disc = b * b - 4 * a * c;
  if (a < 1e-12 || disc < 0) return false;
  const double s = (-b - std::sqrt(disc)) / (2 * a);
  if (s <= 0) return false;
  *X = o + s * d;
  *normal = cv::Vec3d((*X)[0], 0, (*X)[2]) / radius;
  return true;
}

}  // namespace

Status ModelExtensionOptions::Check() const {
  auto fail = [](const char* what) { return Status::Error(std::string("model extension: ") + what); };
  if (min_tracked < 0) return fail("min_tracked must be >= 0");
  if (!(min_view_step_deg >= 0)) return fail("min_view_step_deg must be >= 0");
  if (!(max_pose_reproj_px > 0)) return fail("max_pose_reproj_px must be > 0");
  if (grid_cells < 1 || corners_per_cell < 1) return fail("grid_cells and corners_per_cell must be >= 1");
  if (!(max_view_angle_deg > 0 && max_view_angle_deg < 90))
    return fail("max_view_angle_deg must be in (0, 90)");
  if (!(min_axis_distance_mm >= 0 && max_axis_distance_mm > min_axis_distance_mm))
    return fail("need 0 <= min_axis_distance_mm < max_axis_distance_mm");
  if (!(max_reprojection_px > 0)) return fail("max_reprojection_px must be > 0");
  if (max_new_features < 1) return fail("max_new_features must be >= 1");
  if (max_features < 1) return fail("max_features must be >= 1");
  return Status::Ok();
}

ModelExtender::ModelExtender(const StereoRig& rig, const ModelExtensionOptions& options,
                             const StereoSettings& stereo)
    : rig_(rig), options_(options), stereo_(stereo) {}

void ModelExtender::reset(const FaceModel& model) {
  views_.assign(1, View{model.initial_pose().R, {}, -1});
  extensions_ = 0;
}

std::vector<int> ModelExtender::forget(std::span<const int> feature_ids) {
  std::vector<int> keyframes;
  for (size_t v = views_.size(); v-- > 1;) {
    std::vector<int>& ids = views_[v].ids;
    std::erase_if(ids, [&](int id) {
      return std::find(feature_ids.begin(), feature_ids.end(), id) != feature_ids.end();
    });
    if (views_[v].keyframe < 0 || !ids.empty()) continue;
    keyframes.push_back(views_[v].keyframe);
    views_.erase(views_.begin() + v);
  }
  return keyframes;
}

bool ModelExtender::wants_extension(const Pose& pose, const int tracked_inliers[2],
                                    double mean_reproj_px) const {
  if (!options_.enabled || views_.empty() || !(mean_reproj_px <= options_.max_pose_reproj_px))
    return false;
  if (std::min(tracked_inliers[0], tracked_inliers[1]) >= options_.min_tracked) return false;
  for (const View& v : views_)
    if (rotation_angle_deg(v.R, pose.R) < options_.min_view_step_deg) return false;
  return true;
}

Status ModelExtender::extend(const StereoFrame& frame, const Pose& pose, NccKernel& kernel,
                             FaceModel* model, ExtensionReport* report) {
  *report = ExtensionReport{};
  views_.push_back(View{pose.R, {}, -1});  // tried from here: not again at every frame
  ++extensions_;
  const Region region = search_region(rig_, *model, pose, options_);
  if (region.empty() || region.box[0].area() == 0 || region.box[1].area() == 0) return Status::Ok();

  // The region minus what the model already covers: the newly exposed side.
  cv::Mat mask = cv::Mat::zeros(rig_.image_height, rig_.image_width, CV_8UC1);
  cv::fillConvexPoly(mask, region.hull[0], 255);
  const YawPitchRoll ypr = ypr_from_rotation(pose.R);
  const int sep = static_cast<int>(std::ceil(options_.min_corner_separation_px));
  for (const Feature& f : model->features) {
    cv::Point2d p;
    if (f.visible(ypr) && project(rig_, Camera::kRight, pose.apply(f.position), &p))
      cv::circle(mask, cv::Point(cvRound(p.x), cvRound(p.y)), sep, 0, cv::FILLED);
  }
  const std::vector<cv::Point2f> corners = grid_corners(
      frame.right, region.box[0], options_.grid_cells, options_.corners_per_cell, mask);
  report->corners = static_cast<int>(corners.size());
  if (corners.empty()) return Status::Ok();

  // §4.1.2 as at creation: the match must fall in the other image's region.
  const cv::Rect left_box = region.box[1];
  EpipolarBandOptions band;
  WindowFn forward = [&](const cv::Point2f& p) {
    std::vector<cv::Rect> out;
    for (const cv::Rect& w : epipolar_search_windows(rig_, Camera::kRight, p, band))
      if (cv::Rect c = w & left_box; c.area() > 0) out.push_back(c);
    return out;
  };
  WindowFn backward = [&](const cv::Point2f& p) {
    return epipolar_search_windows(rig_, Camera::kLeft, p, band);
  };
  StereoMatchOptions mo;
  mo.sizes = stereo_.sizes;
  mo.min_size_score = stereo_.threshold;
  mo.rule = stereo_.rule;
  // Each texture warped to the left camera's view of the cylinder surface under it: at a
  // turn the two cameras see the side of the head foreshortened by different amounts.
  const double radius = model->cylinder.radius_mm > 0 ? model->cylinder.radius_mm : 75;
  PatchWarpFn warp;
  if (options_.warp_stereo)
    warp = [&](size_t i, cv::Matx22d* A) {
      cv::Vec3d X, n;
      return cylinder_point(rig_, pose, radius, corners[i], &X, &n) &&
             texture_warp(rig_, X, n, Camera::kRight, pose, Camera::kLeft, pose, A);
    };
  std::vector<StereoMatch> matches;
  if (Status s = match_stereo(kernel, frame.right, frame.left, corners, forward, backward, mo,
                              &matches, warp);
      !s.ok())
    return Status::Error("model extension: " + s.message());

  // Face shape and size (§4.2.1) in model coordinates through the current pose (§5.4.1).
  double y_min = 1e9, y_max = -1e9;
  for (const Feature& f : model->features) {
    y_min = std::min(y_min, f.position[1]);
    y_max = std::max(y_max, f.position[1]);
  }
  y_min -= options_.height_margin_mm;
  y_max += options_.height_margin_mm;
  const double cos_view = std::cos(options_.max_view_angle_deg * kDeg);
  struct Candidate {
    const StereoMatch* match;
    cv::Vec3d X_model;
  };
  std::vector<Candidate> kept;
  for (const StereoMatch& m : matches) {
    if (!m.accepted()) continue;
    ++report->matched;
    const TriangulatedPoint X = triangulate(rig_, m.src, m.dst);
    if (!X.valid || X.max_error_px() > options_.max_reprojection_px) {
      ++report->rejected_shape;
      continue;
    }
    const cv::Vec3d Xm = pose.R.t() * (X.X - pose.t);
    const double axis = std::hypot(Xm[0], Xm[2]);
    const cv::Vec3d normal = axis > 1e-9 ? cv::Vec3d(Xm[0], 0, Xm[2]) / axis : cv::Vec3d(0, 0, -1);
    const bool on_face = axis > options_.min_axis_distance_mm &&
                         axis < options_.max_axis_distance_mm && Xm[1] >= y_min &&
                         Xm[1] <= y_max &&
                         normal.dot(view_direction(rig_, Xm, Camera::kRight, pose)) >= cos_view;
    if (!on_face) {
      ++report->rejected_shape;
      continue;
    }
    kept.push_back({&m, Xm});
  }
  // The best-correlating first, each at a distance from the model and from each other.
  std::stable_sort(kept.begin(), kept.end(), [](const Candidate& a, const Candidate& b) {
    return a.match->score > b.match->score;
  });
  std::vector<Candidate> added;
  for (const Candidate& c : kept) {
    if (static_cast<int>(added.size()) >= options_.max_new_features) break;
    bool apart = true;
    for (const Feature& f : model->features)
      apart &= cv::norm(f.position - c.X_model) >= options_.min_point_separation_mm;
    for (const Candidate& a : added)
      apart &= cv::norm(a.X_model - c.X_model) >= options_.min_point_separation_mm;
    const cv::Mat rp = cut_patch(frame.right, c.match->src, stereo_.texture_side);
    const cv::Mat lp = cut_patch(frame.left, c.match->dst, stereo_.texture_side);
    if (apart && !rp.empty() && !lp.empty()) added.push_back(c);
  }
  if (added.empty()) return Status::Ok();

  Keyframe key;
  key.frame = frame.index;
  key.right_from_model = pose;
  report->keyframe = model->add_keyframe(std::move(key));
  for (const Candidate& c : added) {
    Feature f;
    f.position = c.X_model;
    f.azimuth_deg = model->azimuth_deg(f.position);
    f.limits = model->occlusion_limits(f.position);
    f.provenance = {FeatureOrigin::kExtension, frame.index, report->keyframe};
    // The jaw and chin below the creation face's mouth line move when the driver talks.
    f.region = f.position[1] > model->lower_face_y_mm ? FeatureRegion::kDeformable
                                                      : FeatureRegion::kRigid;
    for (Camera cam : {Camera::kRight, Camera::kLeft}) {
      Texture t;
      t.patch = cut_patch(cam == Camera::kRight ? frame.right : frame.left,
                          cam == Camera::kRight ? c.match->src : c.match->dst, stereo_.texture_side);
      t.camera = cam;
      t.frame = frame.index;
      t.right_from_model = pose;
      f.cluster.push_back(std::move(t));
    }
    const int id = model->add_feature(std::move(f));
    report->new_ids.push_back(id);
    Keyframe& k = model->keyframes.back();
    k.observations.push_back({id, Camera::kRight, c.match->src});
    k.observations.push_back({id, Camera::kLeft, c.match->dst});
  }
  views_.back().ids = report->new_ids;
  views_.back().keyframe = report->keyframe;
  return Status::Ok();
}

}  // namespace gazeflow
