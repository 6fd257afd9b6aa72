// The stereo driver simulator (docs/simulator.md): renders both cameras of the §7.1 rig
// watching a textured 3D head driven by a scenario, with exact ground truth (truth.csv).
//
//   std::unique_ptr<Simulator> sim;
//   if (Status s = Simulator::Create(options, &sim); !s) ...;
//   cv::Mat left, right; TruthRow truth;
//   for (int f = 0; f < sim->frame_count(); ++f) sim->render(f, &left, &right, &truth);
//
// or render a whole session directory with render_session().
#pragma once
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "engine/gaze/zones.h"
#include "engine/geometry/stereo_rig.h"
#include "host/io/truth_csv.h"
#include "host/sim/head_model.h"
#include "host/sim/rasterizer.h"
#include "host/sim/scenario.h"
#include "host/sim/scene_props.h"
#include "host/sim/sensor.h"
#include "host/sim/shading.h"
#include "host/sim/sim_options.h"
#include "base/status.h"

namespace gazeflow {

enum class SimCam { kRight = 0, kLeft = 1 };

class Simulator {
 public:
  // Validates the options, loads the face photo and builds the scene; errors are one line.
  static Status Create(const SimOptions& options, std::unique_ptr<Simulator>* out);

  const SimOptions& options() const { return options_; }
  StereoRig rig() const { return rig_; }
  const std::vector<Zone>& zones() const { return zones_; }
  int frame_count() const { return frame_count_; }
  double time_of(int frame) const { return frame / rig_.fps; }
  const HeadModel& head() const { return *head_; }
  // The head's landmarks in the head frame (nose tip, eye corners, ...).
  const std::vector<HeadLandmark>& landmarks() const { return head_->landmarks(); }
  // The scene at a frame's exposure centre.
  SceneState state(int frame) const { return scenario_->at(time_of(frame)); }
  // The scenario's time line (its hard cases: scenario().events()).
  const Scenario& scenario() const { return *scenario_; }
  // Ground truth of a frame without rendering it (occluded needs a render: false here).
  TruthRow truth(int frame) const;
  // head frame -> right camera frame of a state.
  static void head_pose(const SceneState& s, cv::Matx33d* R, cv::Vec3d* t);

  // Renders frame `frame` (any order; same frame = same pixels). Either image may be null.
  // A black frame (SceneState::black) is all zero in both cameras, and occluded in truth.
  void render(int frame, cv::Mat* left, cv::Mat* right, TruthRow* truth);

  // Renders an arbitrary scene state (no motion blur); `noise_seed` seeds the sensor noise.
  void render_state(const SceneState& s, uint64_t noise_seed, cv::Mat* left, cv::Mat* right);

  // The surface seen at pixel (x, y) of `cam` in the last rendered frame (the pose and the
  // expression at the exposure centre, before blur): its point in the right camera frame and
  // the object.
  bool point_at(SimCam cam, int x, int y, cv::Vec3d* point_right, SimObject* object) const;
  // Fraction of the head's pixels hidden by the hand in the last render of `cam`.
  double last_occlusion(SimCam cam) const { return last_occlusion_[static_cast<int>(cam)]; }

 private:
  Simulator() = default;
  Status init();
  // The head mesh of each sub-state: the shared neutral one, or a deformed copy (valid until
  // the next call).
  std::vector<const Mesh*> head_meshes(const std::vector<SceneState>& subs);
  // Renders one camera to grey levels (CV_32F, no noise) for the exposure's sub-states, whose
  // head meshes are `meshes`.
  void render_camera(int c, const std::vector<SceneState>& subs,
                     const std::vector<const Mesh*>& meshes, double gain, cv::Mat* grey);
  Lights make_lights(const SceneState& s, double gain) const;
  // A black frame: zero images, nothing visible in the last render.
  void render_black(cv::Mat* left, cv::Mat* right);
  std::vector<SceneState> exposure_states(double t) const;

  SimOptions options_;
  StereoRig rig_;
  SimCamera cams_[2];  // right, left
  std::vector<Zone> zones_;
  std::unique_ptr<Scenario> scenario_;
  std::shared_ptr<const HeadModel> head_;
  std::deque<Mesh> expression_meshes_;  // one per sub-state with an expression (stable addresses)
  Prop hand_;
  cv::Vec3f hand_center_;
  float hand_radius_ = 0;
  std::vector<Prop> props_;
  std::unique_ptr<Sensor> sensor_;
  int frame_count_ = 0;
  double brightness_ = 80, exposure_s_ = 0.008, focus_mm_ = 750, gain_ = 1;
  double face_radiance_ = 1;  // mean face grey level per unit gain at the start
  bool calibrating_ = false;  // markers off while measuring the face

  // Static cabin per camera: IR-lit and ambient-lit layers (pre-blurred), depth, ids.
  cv::Mat static_ir_[2], static_sun_[2];
  VisBuffer static_vis_[2];
  cv::Mat frame_buf_[2];
  // Last render.
  VisBuffer last_vis_[2];
  SceneState last_state_;
  const Mesh* last_head_mesh_ = nullptr;
  double last_occlusion_[2] = {0, 0};
};

// Renders a whole session into `dir` (docs/formats.md): rig.yml and zones.yml (atomic),
// left/ and right/ PNG frames and truth.csv, written as the frames are rendered. `dir` must
// be new, empty or an earlier rendering (prepare_sim_session_dir).
// progress(frame, count) is called after each frame when set.
Status render_session(const SimOptions& options, const std::string& dir,
                      const std::function<void(int, int)>& progress = {});

}  // namespace gazeflow
