// What the pipeline reports for one frame (a poses.csv row before formatting).
#pragma once
#include <opencv2/core.hpp>

#include "engine/gaze/gaze_result.h"
#include "engine/geometry/rotation.h"
#include "engine/pipeline/stage_times.h"

namespace gazeflow {

enum class TrackerState {
  kInitialising,  // no model yet: looking for a frontal face to build one (§4.1)
  kTracking,      // model tracked, pose produced
  kLost,          // model exists but the last frames gave no pose: wider search near it
  kReacquiring,   // lost for longer: searched at the views the model has textures for
};
inline constexpr int kTrackerStates = 4;

const char* tracker_state_name(TrackerState s);

struct FrameResult {
  int frame = 0;
  double time_s = 0;
  bool success = false;
  double confidence = 0;
  YawPitchRoll rotation;                // relative to the model-creation pose
  cv::Vec3d translation_mm{0, 0, 0};    // model centre, right camera frame
  int n_features = 0;                   // features searched (visible model points x cameras)
  int n_inliers = 0;
  double reproj_px = 0;
  TrackerState state = TrackerState::kInitialising;
  bool model_created = false;           // this frame built a (new) model
  GazeResult gaze;                      // chapter 6 (source kNone without a pose)
  StageTimes times;                     // what each stage cost (diagnostics, never an output)
};

}  // namespace gazeflow
