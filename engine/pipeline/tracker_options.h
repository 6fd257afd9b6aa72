// Options of the per-session pose pipeline (FaceTracker): one struct per part, each with a
// comment per field and Check().
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/gaze/gaze_options.h"
#include "engine/match/multisize_rule.h"
#include "engine/model/model_builder.h"
#include "engine/model/model_extender.h"
#include "engine/pipeline/ba_scheduler.h"
#include "engine/pipeline/tracking_state.h"
#include "engine/pose/stereo_pose.h"
#include "engine/track/feature_health.h"
#include "engine/track/reacquisition.h"
#include "engine/track/reregisterer.h"
#include "engine/track/texture_bank.h"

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
  // The multisize decision of model creation (multisize_rule.h, docs/model.md): the sizes'
  // peaks must agree, else the smaller sizes decide. Measured against kSummed with the full
  // pipeline (docs/pipeline.md): mean error lower on yaw_sweep, pitch_roll, driving and fast.
  MultisizeRule stereo_rule = MultisizeRule::kConsistent;
  ModelBuilderOptions model;
  // Frontality of a new model (§4.1: the driver looks at the rig): the model centre must
  // project within this fraction of the face width from the detected face's centre.
  double max_axis_offset = 0.08;       // right camera (the face looks at it)
  double max_axis_offset_left = 0.3;   // left camera: ~0.15 for a frontal face at 15 deg

  // §5.1 tracking: textures (sizes, warping, nearest views) and the search.
  TextureBankOptions textures;
  float track_threshold = 0.7f;        // h_tc for tracking (§5.1)
  int search_radius_px = 16;           // tracking window: (2r+1)^2 candidates around the prediction
  int reacquire_radius_factor = 3;     // windows this many times wider while lost
  ReregisterOptions reregister;        // §5.2
  ModelExtensionOptions extension;     // §5.4.1
  // Stereo sizes of extension: the tracking sizes. On the slanted side of a turned head the
  // 91 px patch spans surfaces at other depths; 21/41/61 halved the depth errors of new
  // points at 61-90 deg of yaw (tests/engine/model/model_extender_test.cc).
  std::vector<int> extension_stereo_sizes{21, 41, 61};
  BaScheduleOptions ba;                // §5.4.2, off the frame path
  FeatureHealthOptions health;         // features that move against the skull

  // The joint stereo LM over both cameras' inliers: measured better than the thesis'
  // inlier-weighted fusion on simulator sessions (pitch especially, docs/pose.md).
  // The adaptive inlier gate (adaptive_inlier_factor) stays off: at 3x the median residual it
  // helped driving and talking but doubled the yaw error at night, where image noise spreads
  // the residuals unevenly over the face (docs/pipeline.md); FeatureHealth handles the mouth.
  StereoPoseOptions pose = [] {
    StereoPoseOptions o;
    o.fusion = StereoFusion::kJointLm;
    return o;
  }();
  // §5.3: while the head turns the pose comes mainly from the camera that tracks with
  // textures seen from its current view (the other one anticipates); when static, both
  // count alike. Each camera's observations weigh 1 / (1 + (m / view_weight_scale_deg)^2),
  // m its mean angle between its view of a feature and the view of the texture that matched
  // it. 0 = equal weights.
  double view_weight_scale_deg = 0;
  int min_inliers = 12;                // fewer -> frame lost (success = 0)
  // A pose this far (deg) from the constant-velocity prediction is a tracking failure, not
  // a head movement: 30 fps heads turn < 200 deg/s (§7.4), so a few deg per frame.
  double max_rotation_jump_deg = 20;
  TrackingStateOptions state;          // loss, re-acquisition, re-initialisation
  ReacquisitionOptions reacquisition;  // the views searched while re-acquiring
  uint32_t seed = 1;                   // RANSAC and cylinder-fit RNG (deterministic)
  GazeOptions gaze;                    // chapter 6: eyes, gaze and zones

  // The tracking sizes (the textures' NCC sizes).
  const std::vector<int>& track_sizes() const { return textures.sizes; }
  Status Check() const;
};

}  // namespace gazeflow
