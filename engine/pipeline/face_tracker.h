// The per-session pose pipeline (thesis chapters 4-5): automatic model creation, multisize
// tracking of the model features in both cameras, RANSAC pose, loss and re-acquisition.
// Split in two phases around the NCC kernel so that a graph can batch the kernel jobs of
// several sessions into one dispatch:
//
//   TrackRequest req;
//   tracker.prepare(frame, kernel, &req);          // may run initialisation itself
//   std::vector<NccResult> res(req.jobs.size());
//   kernel.run(req.images(frame), req.jobs, res);  // or batched with other sessions
//   FrameResult r = tracker.finish(frame, req, res);
//
// prepare/finish of one tracker must be called in frame order from one thread at a time.
#pragma once
#include <array>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "engine/geometry/stereo_rig.h"
#include "engine/model/face_model.h"
#include "engine/model/model_builder.h"
#include "engine/pipeline/frame_result.h"
#include "engine/pipeline/model_initialiser.h"
#include "engine/pipeline/stereo_frame.h"
#include "engine/pose/pose_estimator.h"
#include "engine/pose/stereo_pose.h"
#include "kernels/ncc.h"
#include "base/status.h"

namespace gazeflow {

struct TrackerOptions {
  // §4.1: Viola-Jones frontal face cascade (opencv-data).
  std::string face_cascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
  int face_widen_px = 50;              // Fig. 4.2: box widened outwards by 50 px
  int detect_downscale = 2;            // run V&J on a 1/N image (speed)
  // §4.1: Harris corners on a grid over the face.
  int grid_cells = 6;                  // grid_cells x grid_cells over the widened box
  int corners_per_cell = 5;            // at most
  int min_corners_per_cell = 2;        // on average, else the frame is rejected
  std::vector<int> stereo_sizes{25, 61, 91};  // §4.1.2 stereo matching sizes
  float stereo_threshold = 0.5f;       // h_tc for stereo matching (eq. 4.9)
  std::vector<int> track_sizes{21, 41, 61};   // §7.4.1 tracking sizes
  float track_threshold = 0.7f;        // h_tc for tracking (§5.1)
  int search_radius_px = 16;           // tracking window: (2r+1)^2 candidates around the prediction
  // §5.1.1: warp each texture to the predicted view (affine, from the feature's tangent
  // plane on the model cylinder) when the warp differs from identity by more than this.
  bool warp_textures = true;
  double min_warp = 0.03;
  // Re-registering (§5.2, simplified): after a confident pose, a feature seen from a
  // direction more than this far (deg) from every texture in its cluster gets a new
  // texture cut at its model projection; tracking correlates the textures nearest in view.
  double reregister_deg = 10;
  int max_cluster = 8;               // textures per feature at most
  int textures_per_search = 2;       // nearest-view textures correlated per feature and camera
  double reregister_min_confidence = 0.5;
  ModelBuilderOptions model;
  // Frontality of a new model (§4.1: the driver looks at the rig): the model centre must
  // project within this fraction of the face width from the detected face's centre.
  double max_axis_offset = 0.08;       // right camera (the face looks at it)
  double max_axis_offset_left = 0.3;   // left camera: ~0.15 for a frontal face at 15 deg
  // The joint stereo LM over both cameras' inliers: measured better than the thesis'
  // inlier-weighted fusion on simulator sessions (pitch especially, docs/pose.md).
  StereoPoseOptions pose = [] {
    StereoPoseOptions o;
    o.fusion = StereoFusion::kJointLm;
    return o;
  }();
  int min_inliers = 12;                // fewer -> frame lost (success = 0)
  // A pose this far (deg) from the constant-velocity prediction is a tracking failure, not
  // a head movement: 30 fps heads turn < 200 deg/s (§7.4), so a few deg per frame.
  double max_rotation_jump_deg = 20;
  // Re-acquisition after a loss: the model's features are searched around the last good
  // and the frontal pose; only after this many lost frames (5 s at 30 fps: longer than
  // mirror or tachograph glances) may a new model, with a new rotation reference, replace
  // it, built from the next frontal face.
  int reacquire_frames = 150;
  uint32_t seed = 1;                   // RANSAC and cylinder-fit RNG (deterministic)

  Status Check() const;
};

// The NCC jobs a frame needs. Job images index {0: right, 1: left} of the frame.
struct TrackRequest {
  struct Slot {
    int feature_id;
    Camera camera;
    int texture_index;  // index in the feature's cluster
  };
  std::vector<NccJob> jobs;
  std::vector<Slot> slots;  // slots[i] describes jobs[i]
  bool reacquire = false;   // wide search after a loss
  Pose predicted;           // the pose the windows were placed with (seeds LM)
  FrameResult ready;        // set when no kernel work is needed (searching, init frame)
  bool has_ready = false;
};

struct TrackerStats {
  int init_frame = -1;      // frame of the first model creation
  int models_built = 0;     // 1 + re-initialisations
  int losses = 0;           // tracking -> lost transitions
  int reacquired = 0;       // losses recovered with the same model (same rotation reference)
  int frames = 0, frames_with_pose = 0;
  InitOutcome last_init = InitOutcome::kNoFace;  // why the last initialisation attempt ended
};

class FaceTracker {
 public:
  static Status Create(const StereoRig& rig, const TrackerOptions& options,
                       std::unique_ptr<FaceTracker>* out);
  ~FaceTracker();

  void prepare(const StereoFrame& frame, NccKernel& kernel, TrackRequest* request);
  FrameResult finish(const StereoFrame& frame, const TrackRequest& request,
                     std::span<const NccResult> results);
  // Removes this tracker's textures from the kernel atlas.
  void release(NccKernel& kernel);

  const TrackerStats& stats() const { return stats_; }
  const FaceModel* model() const { return has_model_ ? &model_ : nullptr; }

 private:
  FaceTracker(const StereoRig& rig, const TrackerOptions& options);
  bool try_initialise(const StereoFrame& frame, NccKernel& kernel);
  Pose predict(int frame) const;
  void add_jobs(const Pose& pose, int radius, NccKernel& kernel, TrackRequest* req);
  // The atlas slot of texture k of feature i as seen by camera c, warped to that view.
  struct WarpSlot {
    int id = -1;
    cv::Matx22d A = cv::Matx22d::eye();  // warp the slot currently holds
  };
  int warped_texture(NccKernel& kernel, size_t i, size_t k, Camera c, const Pose& pose);
  // Unit direction from the feature towards camera c, model frame, at a pose.
  cv::Vec3d view_direction(const cv::Vec3d& X, Camera c, const Pose& pose) const;
  void reregister(const StereoFrame& frame, NccKernel& kernel, const Pose& pose);
  NccKernel* kernel_ = nullptr;  // the kernel of the last prepare(), for re-registering

  StereoRig rig_;
  TrackerOptions options_;
  std::unique_ptr<class FaceDetector> detector_;
  std::mt19937 rng_;
  FaceModel model_;
  bool has_model_ = false;
  TrackerState state_ = TrackerState::kSearching;
  std::vector<std::pair<int, Pose>> history_;  // last successful poses (frame, pose)
  int lost_frames_ = 0;
  std::vector<std::vector<std::array<WarpSlot, 2>>> slots_;  // [feature][texture][camera]
  TrackerStats stats_;
};

}  // namespace gazeflow
