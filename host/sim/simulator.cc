// Scene assembly, per-frame rendering and session output of the simulator.
#include "host/sim/simulator.h"

#include "host/sim/session_dir.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/geometry/rotation.h"
#include "host/io/rig_yaml.h"
#include "host/io/zones_yaml.h"
#include "host/sim/face_photo.h"

namespace gazeflow {
namespace {

constexpr double kHeadRadius = 140;     // bounding sphere of head, ears and hair, mm
constexpr double kOccludedFraction = 0.05;  // truth occluded: >= 5 % of the face hidden
constexpr int kStaticBase = 10;         // object ids of the static props start here

}  // namespace

Status Simulator::Create(const SimOptions& options, std::unique_ptr<Simulator>* out) {
  if (Status s = options.Check(); !s) return s;
  std::unique_ptr<Simulator> sim(new Simulator());
  sim->options_ = options;
  if (Status s = sim->init(); !s) return s;
  *out = std::move(sim);
  return Status::Ok();
}

void Simulator::head_pose(const SceneState& s, cv::Matx33d* R, cv::Vec3d* t) {
  *R = rotation_from_ypr(s.head);
  *t = s.head_t;
}

Status Simulator::init() {
  const SimOptions& o = options_;
  rig_ = make_sim_rig(o);
  cams_[0] = SimCamera::right_of(rig_);
  cams_[1] = SimCamera::left_of(rig_);
  zones_ = default_cabin_zones();

  // Face photo: explicit path, forced procedural, or the installed astronaut with fallback.
  std::string path = o.face_photo;
  FacePhoto photo;
  bool have_photo = false;
  if (path == "procedural") {
    path.clear();
  } else if (path.empty()) {
    path = find_face_photo();
    if (!path.empty()) have_photo = load_face_photo(path, &photo).ok();
    if (!have_photo) path.clear();
  } else {
    if (Status s = load_face_photo(path, &photo); !s) return s;
    have_photo = true;
  }
  head_ = HeadModel::shared(have_photo ? path : "procedural", have_photo ? &photo : nullptr);

  if (Status s = Scenario::Create(o, zones_, head_->gaze_origin(), &scenario_); !s) return s;
  frame_count_ = std::max(1, static_cast<int>(std::floor(scenario_->duration_s() * o.fps + 1e-9)));
  brightness_ = o.brightness > 0 ? o.brightness : scenario_->brightness();
  exposure_s_ = (o.exposure_ms > 0 ? o.exposure_ms : scenario_->exposure_ms()) / 1000.0;
  exposure_s_ = std::min(exposure_s_, 1.0 / o.fps);
  focus_mm_ = o.focus_mm > 0 ? o.focus_mm : o.head_distance_mm;
  sensor_ = std::make_unique<Sensor>(o.noise);
  hand_ = make_hand_prop();
  hand_.mesh.bounds(&hand_center_, &hand_radius_);
  props_ = make_cabin_props(cv::Vec3d(0, 0, o.head_distance_mm));

  // Static cabin: rendered once per camera, IR-lit and ambient-lit layers kept apart so the
  // illumination can change per frame; pre-blurred by the defocus at the seat's depth.
  for (int c = 0; c < 2; ++c) {
    VisBuffer& vis = static_vis_[c];
    vis.reset(cv::Rect(0, 0, o.width, o.height));
    std::vector<ShadeObject> objs(props_.size());
    std::vector<const ShadeObject*> ptrs(kStaticBase + props_.size(), nullptr);
    for (size_t i = 0; i < props_.size(); ++i) {
      ProjectedMesh pm;
      project_mesh(props_[i].mesh, cams_[c].R, cams_[c].t, cams_[c], &pm);
      rasterize(props_[i].mesh, pm, static_cast<SimObject>(kStaticBase + i), &vis);
      objs[i].mesh = &props_[i].mesh;
      objs[i].albedo = &props_[i].albedo;
      objs[i].specular = props_[i].specular;
      objs[i].shininess = props_[i].shininess;
      ptrs[kStaticBase + i] = &objs[i];
    }
    const cv::Mat black = cv::Mat::zeros(o.height, o.width, CV_32F);
    SceneState neutral;
    Lights ir = make_lights(neutral, 1.0);
    ir.sun = 0;
    Lights sun = ir;
    sun.ir = 0;
    sun.ambient = 0;
    sun.sun = 1;
    shade(vis, ptrs, ir, cams_[c].center_in_right(), black, &static_ir_[c]);
    shade(vis, ptrs, sun, cams_[c].center_in_right(), black, &static_sun_[c]);
    const double sigma = o.aperture_mm > 0
                             ? defocus_sigma_px(o.head_distance_mm + 250, focus_mm_,
                                                o.aperture_mm, o.focal_px)
                             : 0;
    if (sigma > 0.25) {
      cv::GaussianBlur(static_ir_[c], static_ir_[c], {0, 0}, sigma);
      cv::GaussianBlur(static_sun_[c], static_sun_[c], {0, 0}, sigma);
    }
  }

  // Exposure: the gain that gives the frontal face its mean grey level (auto-exposure at
  // the start of the session, then fixed, so illumination changes show).
  gain_ = 1;
  calibrating_ = true;
  cv::Mat grey;
  SceneState s0 = scenario_->at(0);
  s0.hand = false;
  render_camera(0, {s0}, head_meshes({s0}), 1.0, &grey);
  double sum = 0;
  int n = 0;
  const VisBuffer& v = last_vis_[0];
  for (int y = 0; y < v.roi.height; ++y)
    for (int x = 0; x < v.roi.width; ++x)
      if (v.object[y * v.roi.width + x] == kObjHead) sum += grey.at<float>(y + v.roi.y, x + v.roi.x), ++n;
  if (n < 50) return Status::Error("the head is not in the right camera's view");
  calibrating_ = false;
  face_radiance_ = sum / n;
  gain_ = brightness_ / face_radiance_;
  return Status::Ok();
}

Lights Simulator::make_lights(const SceneState& s, double gain) const {
  Lights L;
  // One pulsed IR illuminator 40 mm below each camera (§1.5, §7.1).
  for (const auto& cam : cams_) L.ir_pos.push_back(cam.center_in_right() + cv::Vec3d(0, 40, 0));
  L.ir = gain * s.ir_gain;
  L.sun_dir = scenario_ ? scenario_->sun_dir() : cv::Vec3d(0, 0, -1);
  L.sun = gain * s.sun_gain;
  L.ambient = gain * 0.03;
  return L;
}

std::vector<SceneState> Simulator::exposure_states(double t) const {
  const SceneState mid = scenario_->at(t);
  if (exposure_s_ <= 0) return {mid};
  // Motion blur: sub-poses spread over the exposure, as many as the motion needs (about one
  // per 2 px of image motion of the face), always an odd count centred on t.
  const SceneState a = scenario_->at(t - exposure_s_ / 2), b = scenario_->at(t + exposure_s_ / 2);
  const double z = std::max(200.0, mid.head_t[2]);
  const double dang = rotation_angle_deg(rotation_from_ypr(a.head), rotation_from_ypr(b.head));
  double motion_mm = dang * M_PI / 180 * 100 + cv::norm(a.head_t - b.head_t);
  if (a.hand || b.hand) motion_mm = std::max(motion_mm, cv::norm(a.hand_t - b.hand_t));
  const double eye_mm = std::hypot(a.eye_yaw_deg - b.eye_yaw_deg, a.eye_pitch_deg - b.eye_pitch_deg) *
                        M_PI / 180 * 12;
  // Skin moved by the expression (the amplitudes at parameter 1, expression.h).
  const Expression& ea = a.expression;
  const Expression& eb = b.expression;
  motion_mm = std::max(motion_mm, std::abs(ea.jaw_open - eb.jaw_open) * kJawOpenChinMm +
                                      std::abs(ea.smile - eb.smile) * kSmileCornerMm +
                                      std::abs(ea.brow_raise - eb.brow_raise) * kBrowRaiseMm);
  const double px = std::max(motion_mm, eye_mm) * options_.focal_px / z;
  const int n = std::clamp(1 + 2 * static_cast<int>(px / 4.0), 1, 7);
  if (n == 1) return {mid};
  std::vector<SceneState> subs;
  for (int k = 0; k < n; ++k) {
    const double tk = t + exposure_s_ * ((k + 0.5) / n - 0.5);
    subs.push_back(k == n / 2 ? mid : scenario_->at(tk));
  }
  return subs;
}

std::vector<const Mesh*> Simulator::head_meshes(const std::vector<SceneState>& subs) {
  std::vector<const Mesh*> meshes;
  for (size_t k = 0; k < subs.size(); ++k) {
    // The neutral face renders the shared mesh itself: scenarios without expressions render
    // exactly as they did before expressions existed.
    if (subs[k].expression.neutral()) {
      meshes.push_back(&head_->mesh());
      continue;
    }
    while (expression_meshes_.size() <= k) expression_meshes_.push_back(head_->mesh());
    head_->expressions().apply(subs[k].expression, &expression_meshes_[k]);
    meshes.push_back(&expression_meshes_[k]);
  }
  return meshes;
}

void Simulator::render_camera(int c, const std::vector<SceneState>& subs,
                              const std::vector<const Mesh*>& meshes, double gain,
                              cv::Mat* grey) {
  const SimCamera& cam = cams_[c];
  const SceneState& mid = subs[subs.size() / 2];
  cv::Mat& F = frame_buf_[c];
  cv::addWeighted(static_ir_[c], gain * mid.ir_gain, static_sun_[c], gain * mid.sun_gain, 0, F);

  // Region holding the head (and the hand) over the whole exposure.
  const double sigma = options_.aperture_mm > 0
                           ? defocus_sigma_px(cv::norm(cam.R * mid.head_t + cam.t) - 90, focus_mm_,
                                              options_.aperture_mm, options_.focal_px)
                           : 0;
  const int margin = 4 + static_cast<int>(std::ceil(3 * sigma));
  cv::Rect roi;
  for (const auto& s : subs) {
    roi |= sphere_bbox(cam.R * s.head_t + cam.t, kHeadRadius, cam, margin);
    if (s.hand)
      roi |= sphere_bbox(cam.R * (s.hand_R * cv::Vec3d(hand_center_) + s.hand_t) + cam.t,
                         hand_radius_, cam, margin);
  }
  roi &= cv::Rect(0, 0, cam.width, cam.height);
  last_occlusion_[c] = 0;
  if (roi.area() <= 0) {
    last_vis_[c].reset(cv::Rect());
    *grey = F;
    return;
  }
  cv::Mat acc = cv::Mat::zeros(roi.size(), CV_32F), buf;
  EyeState eyes;
  eyes.center[0] = head_->eyeball_center(-1);
  eyes.center[1] = head_->eyeball_center(1);
  eye_appearance(options_.eyes, &eyes.look);  // validated by SimOptions::Check
  if (!options_.lids_follow_eyes) eyes.look.upper_follow = eyes.look.lower_follow = 0;
  ShadeObject head_obj, hand_obj;
  head_obj.albedo = &head_->albedo();
  head_obj.specular = 0.06f;
  head_obj.shininess = 28.f;
  head_obj.eyes = &eyes;
  if (!options_.markers.empty() && !calibrating_) {
    head_obj.markers = &options_.markers;
    head_obj.marker_radius = options_.marker_radius_mm;
    head_obj.marker_radiance = static_cast<float>(std::min(240.0, 3 * brightness_) * gain / gain_);
  }
  hand_obj.mesh = &hand_.mesh;
  hand_obj.albedo = &hand_.albedo;
  hand_obj.specular = hand_.specular;
  std::vector<const ShadeObject*> objs(kObjHand + 1, nullptr);
  objs[kObjHead] = &head_obj;
  objs[kObjHand] = &hand_obj;
  VisBuffer vis;
  ProjectedMesh pm;
  for (size_t k = 0; k < subs.size(); ++k) {
    const SceneState& s = subs[k];
    vis.reset(roi);
    const VisBuffer& st = static_vis_[c];
    for (int y = 0; y < roi.height; ++y) {
      const int src = st.index(roi.x, roi.y + y);
      std::copy_n(st.depth.begin() + src, roi.width, vis.depth.begin() + y * roi.width);
      for (int x = 0; x < roi.width; ++x)
        if (st.object[src + x] != kObjNone) vis.object[y * roi.width + x] = kObjStatic;
    }
    cv::Matx33d Rh;
    cv::Vec3d th;
    head_pose(s, &Rh, &th);
    const Mesh& head_mesh = *meshes[k];
    project_mesh(head_mesh, cam.R * Rh, cam.R * th + cam.t, cam, &pm);
    rasterize(head_mesh, pm, kObjHead, &vis);
    int head_px = 0, hidden = 0;
    if (s.hand) {
      head_px = static_cast<int>(std::count(vis.object.begin(), vis.object.end(), kObjHead));
      project_mesh(hand_.mesh, cam.R * s.hand_R, cam.R * s.hand_t + cam.t, cam, &pm);
      hidden = rasterize(hand_.mesh, pm, kObjHand, &vis, kObjHead);
    }
    eyes.head_from_eye = rotation_from_ypr({s.eye_yaw_deg, s.eye_pitch_deg, 0});
    eyes.open = s.eye_open;
    head_obj.mesh = &head_mesh;
    head_obj.R = Rh;
    head_obj.t = th;
    hand_obj.R = s.hand_R;
    hand_obj.t = s.hand_t;
    shade(vis, objs, make_lights(s, gain), cam.center_in_right(), F, &buf);
    acc += buf;
    if (k == subs.size() / 2) {
      last_vis_[c] = vis;
      last_occlusion_[c] = head_px > 0 ? static_cast<double>(hidden) / head_px : 0.0;
    }
  }
  acc *= 1.0 / static_cast<double>(subs.size());
  if (sigma > 0.25) cv::GaussianBlur(acc, acc, {0, 0}, sigma, sigma, cv::BORDER_REPLICATE);
  acc.copyTo(F(roi));
  *grey = F;
}

TruthRow Simulator::truth(int frame) const {
  const SceneState s = state(frame);
  TruthRow r;
  r.frame = frame;
  r.time_s = time_of(frame);
  r.yaw_deg = s.head.yaw_deg, r.pitch_deg = s.head.pitch_deg, r.roll_deg = s.head.roll_deg;
  r.tx_mm = s.head_t[0], r.ty_mm = s.head_t[1], r.tz_mm = s.head_t[2];
  r.eye_yaw_deg = s.eye_yaw_deg, r.eye_pitch_deg = s.eye_pitch_deg;
  r.eye_open = s.eye_open;
  // Both eyes are rendered with the same lids (SceneState::eye_open), so they share the closure.
  r.closure_right = r.closure_left = 1 - s.eye_open;
  cv::Matx33d R;
  cv::Vec3d t;
  head_pose(s, &R, &t);
  r.zone = zone_name(zones_, gaze_ray(R, t, head_->gaze_origin(), s.eye_yaw_deg, s.eye_pitch_deg));
  return r;
}

void Simulator::render(int frame, cv::Mat* left, cv::Mat* right, TruthRow* truth_row) {
  const double t = time_of(frame);
  const std::vector<SceneState> subs = exposure_states(t);
  const std::vector<const Mesh*> meshes = head_meshes(subs);
  last_state_ = subs[subs.size() / 2];
  last_head_mesh_ = meshes[subs.size() / 2];
  if (last_state_.black) {
    render_black(left, right);
    if (truth_row) {
      *truth_row = truth(frame);
      truth_row->occluded = true;  // nothing of the face can be seen
    }
    return;
  }
  cv::Mat grey;
  cv::Mat* outs[2] = {right, left};
  for (int c = 0; c < 2; ++c) {
    render_camera(c, subs, meshes, gain_, &grey);
    if (outs[c]) sensor_->expose(grey, mix_seed(options_.seed, frame, c), outs[c]);
  }
  if (truth_row) {
    *truth_row = truth(frame);
    truth_row->occluded = std::max(last_occlusion_[0], last_occlusion_[1]) >= kOccludedFraction;
  }
}

void Simulator::render_black(cv::Mat* left, cv::Mat* right) {
  for (int c = 0; c < 2; ++c) {
    last_vis_[c].reset(cv::Rect());
    last_occlusion_[c] = 0;
  }
  for (cv::Mat* out : {left, right})
    if (out) {
      out->create(options_.height, options_.width, CV_8UC1);
      out->setTo(0);
    }
}

void Simulator::render_state(const SceneState& s, uint64_t noise_seed, cv::Mat* left,
                             cv::Mat* right) {
  const std::vector<const Mesh*> meshes = head_meshes({s});
  last_state_ = s;
  last_head_mesh_ = meshes[0];
  if (s.black) {
    render_black(left, right);
    return;
  }
  cv::Mat grey;
  cv::Mat* outs[2] = {right, left};
  for (int c = 0; c < 2; ++c) {
    render_camera(c, {s}, meshes, gain_, &grey);
    if (outs[c]) sensor_->expose(grey, mix_seed(noise_seed, 0x57A7E, c), outs[c]);
  }
}

bool Simulator::point_at(SimCam cam, int x, int y, cv::Vec3d* point, SimObject* object) const {
  const int c = static_cast<int>(cam);
  const VisBuffer* vis = &last_vis_[c];
  if (!vis->roi.contains({x, y}) || vis->object[vis->index(x, y)] == kObjStatic ||
      vis->object[vis->index(x, y)] == kObjNone)
    vis = &static_vis_[c];
  if (!vis->roi.contains({x, y})) return false;
  const int i = vis->index(x, y);
  const int id = vis->object[i];
  if (id == kObjNone || vis->tri[i] < 0) return false;
  const Mesh* mesh;
  cv::Matx33d R = cv::Matx33d::eye();
  cv::Vec3d t(0, 0, 0);
  if (id == kObjHead) {
    mesh = last_head_mesh_ ? last_head_mesh_ : &head_->mesh();
    head_pose(last_state_, &R, &t);
  } else if (id == kObjHand) {
    mesh = &hand_.mesh;
    R = last_state_.hand_R;
    t = last_state_.hand_t;
  } else {
    mesh = &props_[id - kStaticBase].mesh;
  }
  const cv::Vec3i& tr = mesh->tris[vis->tri[i]];
  const double w1 = vis->w1[i], w2 = vis->w2[i], w0 = 1 - w1 - w2;
  const cv::Vec3d P = w0 * cv::Vec3d(mesh->pos[tr[0]]) + w1 * cv::Vec3d(mesh->pos[tr[1]]) +
                      w2 * cv::Vec3d(mesh->pos[tr[2]]);
  *point = R * P + t;
  if (object) *object = static_cast<SimObject>(id >= kStaticBase ? kObjStatic : id);
  return true;
}

Status render_session(const SimOptions& options, const std::string& dir,
                      const std::function<void(int, int)>& progress) {
  std::unique_ptr<Simulator> sim;
  if (Status s = Simulator::Create(options, &sim); !s) return s;
  namespace fs = std::filesystem;
  if (Status s = prepare_sim_session_dir(dir); !s) return s;
  std::error_code ec;
  for (const char* sub : {"left", "right"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());
  }
  if (Status s = save_rig((fs::path(dir) / "rig.yml").string(), sim->rig()); !s) return s;
  if (Status s = save_zones((fs::path(dir) / "zones.yml").string(), sim->zones()); !s) return s;
  const std::string truth_path = (fs::path(dir) / "truth.csv").string();
  std::ofstream truth(truth_path, std::ios::trunc);
  if (!truth) return Status::Error(truth_path + ": cannot open for writing");
  truth << kTruthHeader << "\n";
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, 1};
  cv::Mat left, right;
  TruthRow row;
  char name[32];
  for (int f = 0; f < sim->frame_count(); ++f) {
    sim->render(f, &left, &right, &row);
    std::snprintf(name, sizeof name, "%06d.png", f);
    for (auto [sub, img] : {std::pair{"left", &left}, std::pair{"right", &right}}) {
      const std::string p = (fs::path(dir) / sub / name).string();
      bool ok = false;
      try {
        ok = cv::imwrite(p, *img, png);
      } catch (const cv::Exception&) {
        ok = false;
      }
      if (!ok) return Status::Error(p + ": cannot write the frame");
    }
    truth << format_truth_row(row) << "\n";
    truth.flush();
    if (!truth) return Status::Error(truth_path + ": write failed");
    if (progress) progress(f + 1, sim->frame_count());
  }
  return Status::Ok();
}

}  // namespace gazeflow
