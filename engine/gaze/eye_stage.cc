// Chapter 6 per frame: eye jobs, pupil fits, openness, direction, gaze ray and zone.
#include "engine/gaze/eye_stage.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/gaze/eye_geometry.h"
#include "engine/gaze/iris_fit.h"
#include "engine/gaze/lid_aperture.h"
#include "engine/gaze/pupil_fit.h"
#include "engine/geometry/projection.h"
#include "engine/geometry/triangulation.h"

namespace gazeflow {
namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr const char* kEyeNames[2] = {"eye_right", "eye_left"};
// Below this vertical foreshortening (a view nearly along the face's up axis) the aperture
// is not scaled further.
constexpr double kMinForeshortening = 0.1;
// The lower lid's learned position below the eye's head-fixed point: range and resolution
// in iris radii.
constexpr double kLowerLidRange[2] = {-1.0, 3.0};
constexpr double kLowerLidResolution = 0.01;

double angle_deg(const cv::Vec3d& a, const cv::Vec3d& b) {
  return std::atan2(cv::norm(a.cross(b)), a.dot(b)) / kDeg;
}
}  // namespace

const char* gaze_source_name(GazeSource s) {
  switch (s) {
    case GazeSource::kEyes: return "eyes";
    case GazeSource::kHeld: return "held";
    case GazeSource::kHead: return "head";
    case GazeSource::kNone: break;
  }
  return "";
}

Status EyeStage::Create(const StereoRig& rig, const GazeOptions& options,
                        std::unique_ptr<EyeStage>* out) {
  if (Status s = options.Check(); !s.ok()) return s;
  std::unique_ptr<EyeStage> st(new EyeStage(rig, options));
  if (Status s = EyeLocator::Create(options, &st->locator_); !s.ok()) return s;
  *out = std::move(st);
  return Status::Ok();
}

EyeStage::EyeStage(const StereoRig& rig, const GazeOptions& options)
    : rig_(rig),
      options_(options),
      ocular_(options.ocular),
      lid_closure_{LidClosure(options.closure), LidClosure(options.closure)},
      lower_lid_{ValueHistogram(kLowerLidRange[0], kLowerLidRange[1], kLowerLidResolution),
                 ValueHistogram(kLowerLidRange[0], kLowerLidRange[1], kLowerLidResolution)} {}

int EyeStage::eyes() const { return eye_[0].present + eye_[1].present; }

Status EyeStage::release(NccKernel& ncc) {
  for (Eye& e : eye_)
    for (int& id : e.texture)
      if (id >= 0) {
        if (Status s = ncc.remove_texture(id); !s.ok()) return s;
        id = -1;
      }
  return Status::Ok();
}

double EyeStage::aperture_px(const Eye& e, Camera cam, const cv::Vec3d& X) const {
  const cv::Vec3d Xc = to_camera_frame(rig_, cam, X);
  return e.aperture_mm * intrinsics(rig_, cam).K(0, 0) / std::max(1.0, Xc[2]);
}

double EyeStage::iris_px(Camera cam, const cv::Vec3d& X) const {
  const cv::Vec3d Xc = to_camera_frame(rig_, cam, X);
  return options_.iris_radius_mm * intrinsics(rig_, cam).K(0, 0) / std::max(1.0, Xc[2]);
}

bool EyeStage::sees(Camera cam, const cv::Vec3d& X, const cv::Vec3d& rest) const {
  return angle_deg(camera_centre(rig_, cam) - X, rest) <= options_.max_view_angle_deg;
}

Status EyeStage::init(const StereoFrame& frame, FaceModel* model, NccKernel& ncc,
                      ProjectionKernel& projections) {
  if (Status s = release(ncc); !s.ok()) return s;
  eye_[0] = eye_[1] = Eye{};
  has_last_ = false;
  ocular_.reset();
  // The eyes' rest direction is the face normal of rotation 0 (docs/formats.md: the creation pose
  // faces along -z of the right camera), so eye angles follow the head angles' convention.
  // (The model's V0 points at the rig's midpoint, 8 deg off for a 200 mm baseline.)
  v0_ = cv::Vec3d(0, 0, -1);
  std::erase_if(model->landmarks,
                [](const Landmark& l) { return l.name.rfind("eye_", 0) == 0; });
  const Pose pose = model->initial_pose();
  const cv::Mat* images[2] = {&frame.right, &frame.left};
  EyeFeatures2d found[2][2];  // [camera][side]
  for (Camera cam : {Camera::kRight, Camera::kLeft}) {
    // The face box: where the model's features project.
    std::vector<cv::Point> px;
    for (const Feature& f : model->features) {
      cv::Point2d p;
      if (project(rig_, cam, pose.apply(f.position), &p)) px.emplace_back(cvRound(p.x), cvRound(p.y));
    }
    if (px.size() < 4) continue;
    if (Status s = locator_->locate(*images[static_cast<int>(cam)], cv::boundingRect(px),
                                    projections, found[static_cast<int>(cam)]);
        !s.ok())
      return s;
  }
  const int side_len = options_.eye_sizes.back();
  for (int side = 0; side < 2; ++side) {
    const EyeFeatures2d& r = found[0][side];
    const EyeFeatures2d& l = found[1][side];
    if (!r.found || !l.found) continue;
    const TriangulatedPoint X = triangulate(rig_, r.pupil, l.pupil);
    // A pupil pair that does not triangulate near the face is a wrong eye in one image.
    if (!X.valid || X.max_error_px() > 3.0 || cv::norm(X.X - model->centre_in_cam) > 150) continue;
    Eye& e = eye_[side];
    e.pupil = X.X - model->centre_in_cam;  // model frame at the identity creation pose
    e.aperture_mm = r.aperture_px * X.X[2] / rig_.right.K(0, 0);
    if (r.corners && l.corners) {
      const TriangulatedPoint in = triangulate(rig_, r.inner, l.inner);
      const TriangulatedPoint out = triangulate(rig_, r.outer, l.outer);
      if (in.valid && out.valid && in.max_error_px() < 3.0 && out.max_error_px() < 3.0) {
        const double d = cv::norm(in.X - out.X);
        if (d > 0.6 * e.aperture_mm && d < 1.5 * e.aperture_mm) e.aperture_mm = d;
        model->landmarks.push_back({std::string(kEyeNames[side]) + "_inner", in.X - model->centre_in_cam});
        model->landmarks.push_back({std::string(kEyeNames[side]) + "_outer", out.X - model->centre_in_cam});
      }
    }
    // Re-fit both pupils exactly as tracking will (same window for this aperture), so the
    // rest position is the reference the frames are compared with (eq. 6.6-6.7).
    cv::Point2d px[2] = {r.pupil, l.pupil};
    for (Camera cam : {Camera::kRight, Camera::kLeft}) {
      const int c = static_cast<int>(cam);
      bool ok;
      cv::Point2d p;
      if (Status s = fit_pupil_in_image(*images[c], px[c], aperture_px(e, cam, X.X), options_,
                                        options_.pupil_passes + 2, projections, &ok, &p);
          !s.ok())
        return s;
      if (ok) px[c] = p;
    }
    // The rest is where tracking will measure: the iris' centre when both cameras see it.
    if (options_.use_iris) {
      cv::Point2d iris[2];
      bool both = true;
      for (Camera cam : {Camera::kRight, Camera::kLeft}) {
        const int c = static_cast<int>(cam);
        const IrisFit f = fit_iris_refined(*images[c], px[c], iris_px(cam, X.X),
                                           options_.iris_passes + 1, options_.iris);
        both = both && f.ok;
        iris[c] = f.centre;
      }
      if (both)
        for (int c = 0; c < 2; ++c)
          px[c] = cv::norm(px[c] - iris[c]) <= options_.iris_agreement * iris_px(static_cast<Camera>(c), X.X)
                      ? 0.5 * (px[c] + iris[c]) : iris[c];
    }
    const TriangulatedPoint X2 = triangulate(rig_, px[0], px[1]);
    if (X2.valid && X2.max_error_px() <= 3.0) e.pupil = X2.X - model->centre_in_cam;
    model->landmarks.push_back({std::string(kEyeNames[side]) + "_pupil", e.pupil});
    for (Camera cam : {Camera::kRight, Camera::kLeft}) {
      const int c = static_cast<int>(cam);
      const cv::Rect patch(cvRound(px[c].x) - side_len / 2, cvRound(px[c].y) - side_len / 2,
                           side_len, side_len);
      if ((patch & cv::Rect(0, 0, images[c]->cols, images[c]->rows)) != patch) continue;
      NccTexture t{(*images[c])(patch).clone(), options_.eye_sizes};
      if (Status s = ncc.add_texture(t, &e.texture[c]); !s.ok()) return s;
    }
    e.present = true;
  }
  return Status::Ok();
}

void EyeStage::add_jobs(const Pose& predicted, int radius, std::vector<NccJob>* jobs,
                        std::vector<EyeSlot>* slots) const {
  const cv::Rect image(0, 0, rig_.image_width, rig_.image_height);
  for (int side = 0; side < 2; ++side) {
    const Eye& e = eye_[side];
    if (!e.present) continue;
    const cv::Vec3d X = predicted.apply(e.pupil);
    const cv::Vec3d rest = predicted.R * v0_;
    for (Camera cam : {Camera::kRight, Camera::kLeft}) {
      const int c = static_cast<int>(cam);
      cv::Point2d px;
      if (e.texture[c] < 0 || !sees(cam, X, rest) || !project(rig_, cam, X, &px)) continue;
      // The pupil moves within the aperture on top of the prediction error.
      const int r = radius + cvRound(0.5 * options_.max_pupil_offset * aperture_px(e, cam, X));
      const cv::Rect w(cvRound(px.x) - r, cvRound(px.y) - r, 2 * r + 1, 2 * r + 1);
      if ((w & image).area() == 0) continue;
      jobs->push_back({c, e.texture[c], w});
      slots->push_back({side, cam});
    }
  }
}

void EyeStage::head_only(const Pose& pose, GazeResult* out) const {
  out->source = GazeSource::kHead;
  out->ray.dir = pose.R * v0_;
  out->ray.dir /= cv::norm(out->ray.dir);
  out->eye_yaw_deg = out->eye_pitch_deg = 0;
  const YawPitchRoll ypr = ypr_from_rotation(pose.R);
  if (std::abs(ypr.yaw_deg) >= options_.head_only_yaw_deg) {
    // A turned head with no pupil: the zone nearest to where the head points (a mirror).
    double best = options_.head_zone_max_deg;
    for (size_t i = 0; i < options_.zones.size(); ++i) {
      const double a = angle_to_point_deg(out->ray, options_.zones[i].center);
      if (a <= best) best = a, out->zone = static_cast<int>(i);
    }
  } else {
    out->zone = find_zone(options_.zones, out->ray);
  }
}

Status EyeStage::measure(const StereoFrame& frame, const Pose& pose, std::span<const EyeSlot> slots,
                         std::span<const NccResult> results, ProjectionKernel& projections,
                         GazeResult* out) {
  *out = GazeResult{};
  const double r = ocular_.radius_mm();
  out->ocular_radius_mm = r;
  out->radius_converged = ocular_.converged();
  // Gaze origin (eq. 6.13): between the eyeball centres, or the one eye located.
  cv::Vec3d origin_model(0, 0, 0);
  int n_eyes = 0;
  for (const Eye& e : eye_)
    if (e.present) origin_model += eyeball_centre(e.pupil, v0_, r), ++n_eyes;
  out->ray.origin = n_eyes ? pose.apply(origin_model / n_eyes) : pose.t;

  struct Obs {
    int eye;
    Camera cam;
    cv::Point2d model_px;  // the pupil at rest, projected at this pose (x_e,0 across pose)
    double ap_px;
    bool ncc_ok;
    cv::Point2d centre;
    bool fit_ok = false;
    bool no_pupil = false;  // the window shows no pupil at all
    double sigma_u = 0, sigma_v = 0;
    bool iris_ok = false;   // the limbus was fitted: the eye is open, o.centre is its centre
    cv::Point2d predicted;  // where the last eye direction puts the eye at this pose
  };
  std::vector<Obs> obs;
  for (size_t i = 0; i < slots.size() && i < results.size(); ++i) {
    const Eye& e = eye_[slots[i].eye];
    const Camera cam = slots[i].camera;
    const cv::Vec3d X = pose.apply(e.pupil);
    Obs o{slots[i].eye, cam, {}, aperture_px(e, cam, X), false, {}};
    if (!sees(cam, X, pose.R * v0_) || !project(rig_, cam, X, &o.model_px)) continue;
    const NccResult& res = results[i];
    const double mean_score = res.n_sizes ? res.score / res.n_sizes : 0;
    const cv::Point2d peak(res.subpixel.x, res.subpixel.y);
    // §6.1.2: correlation at least the threshold, near where the pose puts the eye.
    o.ncc_ok = res.valid && mean_score >= options_.eye_threshold &&
               cv::norm(peak - o.model_px) <= options_.max_pupil_offset * o.ap_px;
    // The window starts where the last measured eye direction puts the pupil at this pose
    // (eyes fixate between saccades); the template at rest is a poor guide once it turns.
    o.centre = o.model_px;
    if (has_last_) {
      EyeRay rest = make_eye_ray(rig_, cam, pose, e.pupil, v0_, o.model_px);
      const cv::Vec3d c = rest.pupil0 - r * rest.v0;
      cv::Point2d p;
      if (project(rig_, cam, c + r * (pose.R * last_dir_model_), &p) &&
          cv::norm(p - o.model_px) <= options_.max_pupil_offset * o.ap_px)
        o.centre = p;
    }
    o.predicted = o.centre;
    obs.push_back(o);
  }
  // §6.1.3: every eye patch of the frame in one projection batch per pass.
  const cv::Mat* images[2] = {&frame.right, &frame.left};
  for (int pass = 0; pass < options_.pupil_passes && !obs.empty(); ++pass) {
    std::vector<cv::Mat> patches;
    std::vector<ProjectionJob> jobs;
    std::vector<cv::Point> origins;
    std::vector<int> which;
    for (size_t k = 0; k < obs.size(); ++k) {
      Obs& o = obs[k];
      const int w = std::max(5, cvRound(options_.window_width * o.ap_px));
      const int h = std::max(5, cvRound(options_.window_height * o.ap_px));
      const cv::Rect win(cvRound(o.centre.x - w / 2.0), cvRound(o.centre.y - h / 2.0), w, h);
      EyePatch p = preprocess_eye(*images[static_cast<int>(o.cam)], win,
                                  cvRound(options_.glint * o.ap_px), options_.pupil_fraction * w * h);
      o.fit_ok = false;
      o.no_pupil = p.image.empty() && !p.window.empty();
      if (p.image.empty()) continue;
      jobs.push_back({static_cast<int>(patches.size()), cv::Rect(0, 0, p.image.cols, p.image.rows)});
      patches.push_back(p.image);
      origins.push_back(p.window.tl());
      which.push_back(static_cast<int>(k));
    }
    std::vector<ProjectionResult> res(jobs.size());
    if (Status s = projections.run(patches, jobs, res); !s.ok()) return s;
    for (size_t j = 0; j < jobs.size(); ++j) {
      Obs& o = obs[which[j]];
      const PupilFit f = fit_pupil(res[j], cv::Point2d(origins[j]));
      if (!f.ok) continue;
      o.fit_ok = true;
      o.centre = f.centre;
      o.sigma_u = f.sigma_u;
      o.sigma_v = f.sigma_v;
    }
  }
  // The iris (docs/gaze.md "The iris"), searched from where the last eye direction puts it.
  if (options_.use_iris)
    for (Obs& o : obs) {
      const double R = iris_px(o.cam, pose.apply(eye_[o.eye].pupil));
      // From the prediction, not from the pupil: a small or low-contrast pupil's fit can
      // land on a lash line, the limbus' circle cannot.
      const IrisFit f = fit_iris_refined(*images[static_cast<int>(o.cam)], o.predicted, R,
                                         options_.iris_passes, options_.iris);
      if (!f.ok || cv::norm(f.centre - o.model_px) > options_.max_pupil_offset * o.ap_px) continue;
      o.iris_ok = true;
      // Pupil and limbus are concentric: where both are found and agree, their mean (each
      // has its own error: lid shadows shift the darkest pixels, lash lines the limbus);
      // where they disagree the pupil, tracked by its own template, is kept; where no pupil
      // is found (a lid over it, a glint, a pale pupil) the limbus alone.
      if (!o.fit_ok) {
        o.centre = f.centre;
      } else if (cv::norm(o.centre - f.centre) <= options_.iris_agreement * R) {
        o.centre = 0.5 * (o.centre + f.centre);
      }
    }
  // Openness (§6.1.3): the pupil's height over its width. The thesis divides the height by
  // the height at creation; the width of the same blob is a reference that needs no creation
  // frame and follows the eye's distance and the camera's view (a round pupil reads 1; the
  // lid line of a closed eye, wide and thin, reads ~0.2). Of an eye's cameras, the least open.
  std::vector<EyeRay> rays;
  double open_min[2] = {2, 2};
  for (const Obs& o : obs) {
    if (o.no_pupil && !o.iris_ok) {  // no pupil and no iris where the pose puts the eye: closed
      open_min[o.eye] = 0;
      continue;
    }
    const Eye& e = eye_[o.eye];
    double open;
    if (o.fit_ok && o.sigma_u > 0) {
      open = std::min(1.0, o.sigma_v / o.sigma_u);
      // A lid over the pupil with the limbus' sides in view is a look down or a heavy lid,
      // not a closure: an eye is closed only where no iris is seen either.
      if (o.iris_ok) open = std::max(open, options_.iris_open);
    } else if (o.iris_ok) {
      open = options_.iris_open;
    } else {
      continue;
    }
    // A failed correlation with a round pupil is an occlusion, not a closed eye: unknown.
    if (!o.ncc_ok && !o.iris_ok && open > options_.closed_fraction) continue;
    open_min[o.eye] = std::min(open_min[o.eye], open);
    if (!(o.ncc_ok || o.iris_ok) || open <= options_.closed_fraction) continue;
    const EyeRay ray = make_eye_ray(rig_, o.cam, pose, e.pupil, v0_, o.centre);
    if (angle_deg(eye_direction(ray, r), ray.v0) <= options_.max_eye_angle_deg) rays.push_back(ray);
  }
  // Both eyes look the same way (vergence is ~2 deg at a mirror): keep the largest set of
  // pupils that agree with one of them; a lone pupil is no measurement (one wrong fit would
  // read as a glance).
  if (!rays.empty()) {
    std::vector<cv::Vec3d> dirs;
    for (const EyeRay& e : rays) dirs.push_back(eye_direction(e, r));
    size_t best = 0, best_n = 0;
    for (size_t i = 0; i < dirs.size(); ++i) {
      size_t n = 0;
      for (const cv::Vec3d& d : dirs) n += angle_deg(dirs[i], d) <= options_.consistency_deg;
      if (n > best_n) best_n = n, best = i;
    }
    std::vector<EyeRay> kept;
    if (best_n >= 2) {
      for (size_t i = 0; i < dirs.size(); ++i)
        if (angle_deg(dirs[i], dirs[best]) <= options_.consistency_deg) kept.push_back(rays[i]);
    } else if (has_last_ && frame.time_s - last_time_s_ <= options_.max_hold_s) {
      // A lone pupil counts when it continues the last measured direction (within a
      // saccade's reach of it): the other eye is hidden, not contradicting it.
      const cv::Vec3d last = pose.R * last_dir_model_;
      for (size_t i = 0; i < dirs.size() && kept.empty(); ++i)
        if (angle_deg(dirs[i], last) <= 3 * options_.consistency_deg) kept.push_back(rays[i]);
    }
    rays = std::move(kept);
  }
  for (int s = 0; s < 2; ++s)
    if (open_min[s] <= 1) out->eye_open[s] = open_min[s];
  out->pupils = static_cast<int>(rays.size());

  if (!rays.empty()) {
    out->source = GazeSource::kEyes;
    out->ray.dir = ocular_.direction(rays, pose.R);  // eq. 6.14, both eyes and cameras
    last_dir_model_ = pose.R.t() * out->ray.dir;
    last_time_s_ = frame.time_s;
    has_last_ = true;
  } else if (has_last_ && frame.time_s - last_time_s_ <= options_.max_hold_s &&
             std::abs(ypr_from_rotation(pose.R).yaw_deg) < options_.head_only_yaw_deg) {
    out->source = GazeSource::kHeld;  // §6.1.2: both eyes failed, the last direction holds
    out->ray.dir = pose.R * last_dir_model_;
  } else {
    head_only(pose, out);
  }
  if (out->source != GazeSource::kHead) {
    eye_angles_from_rest(pose.R.t() * out->ray.dir, v0_, &out->eye_yaw_deg, &out->eye_pitch_deg);
    out->zone = find_zone(options_.zones, out->ray);  // eq. 6.16 with the zone sizes
  }
  if (out->zone >= 0) out->zone_name = options_.zones[out->zone].name;
  // Lid closure (docs/gaze.md "Lid closure"): each camera's aperture at the iris' column and
  // the eye's head-fixed height, in iris radii and undone of the view's vertical
  // foreshortening (a head pitched towards or away from the camera), averaged per eye.
  if (options_.measure_lids) {
    double sum[2] = {0, 0};
    int n[2] = {0, 0};
    const cv::Vec3d up = pose.R * cv::Vec3d(0, -1, 0);  // the face's up, model y is down
    for (const Obs& o : obs) {
      const cv::Vec3d X = pose.apply(eye_[o.eye].pupil);
      const double R = iris_px(o.cam, X);
      // A fitted pupil is a disc: its radius is twice its horizontal spread. Only a round
      // one: the fit of a shut eye is the flat lash band, with the lower lid right below.
      // Without one, the lower margin is held where it was measured (it barely moves).
      const bool round = o.fit_ok && o.sigma_u > 0 && o.sigma_v / o.sigma_u > options_.closed_fraction;
      const cv::Vec3d view = cv::normalize(X - camera_centre(rig_, o.cam));
      const double c = up.dot(view);
      const double fore = std::sqrt(std::max(kMinForeshortening, 1 - c * c));
      ValueHistogram& lower = lower_lid_[o.eye];
      const bool held = !round && lower.total() >= options_.lower_lid_min_samples;
      const LidAperture a = measure_lid_aperture(
          *images[static_cast<int>(o.cam)], {o.centre.x, o.model_px.y}, R, options_.lids,
          round ? o.centre.y + 2 * o.sigma_u : NAN,
          held ? o.model_px.y + lower.quantile(0.5) * R * fore : NAN);
      if (!a.ok) continue;
      if (round) lower.add(a.lower_px / (R * fore));
      sum[o.eye] += a.aperture_px / (R * fore);
      ++n[o.eye];
    }
    const double pitch = out->source == GazeSource::kEyes || out->source == GazeSource::kHeld
                             ? out->eye_pitch_deg : NAN;
    double total = 0;
    int eyes = 0;
    for (int s = 0; s < 2; ++s) {
      if (n[s] == 0) continue;
      const double a = sum[s] / n[s];
      lid_closure_[s].add(a, pitch);
      out->closure[s] = lid_closure_[s].closure(a, pitch);
      if (!std::isnan(out->closure[s])) total += out->closure[s], ++eyes;
    }
    if (eyes > 0) out->closure_combined = total / eyes;
  }
  ocular_.add_frame(out->source == GazeSource::kEyes ? rays : std::vector<EyeRay>{}, pose.R,
                    options_.zones, out->zone, out->ray.origin);
  return Status::Ok();
}

}  // namespace gazeflow
