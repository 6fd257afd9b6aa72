// What `gazeflow eval` measures (docs/evaluation.md): the thesis Table 7.1 layout plus
// geodesic, translation, robustness, zone and blink scores, and the options behind them.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "base/status.h"
#include "host/eval/error_stats.h"

namespace gazeflow {

struct EvalOptions {
  // A frame with a pose whose geodesic error exceeds this counts as lost.
  double lost_geodesic_deg = 10.0;
  // A blink is eye_open below this value, in truth and in the estimate.
  double blink_eye_open_below = 0.3;
  // An estimated blink matches a true one when their frame runs overlap after growing
  // each by this many frames (eyelid estimates lag or lead the truth slightly).
  int blink_match_tolerance_frames = 2;
  // Return to frontal (FrontalReturnEval): scored after an excursion of at least
  // min_excursion_deg, on frames whose true relative rotation is below frontal_deg.
  double min_excursion_deg = 45.0;
  double frontal_deg = 3.0;
  Status Check() const;
};

// One cell of Table 7.1: mean |error| of one angle over frames whose |true relative angle|
// falls in [lo, hi) (or [lo, hi] for the last yaw bin).
struct BinError {
  std::string bin;  // "[0,15)", "[45,90]"
  double lo_deg = 0, hi_deg = 0;
  bool hi_inclusive = false;
  int frames = 0;
  double mean_abs_err = std::nan("");
  double thesis = std::nan("");  // the thesis value with BA (Table 7.1)
};

struct TranslationEval {
  ErrorStats residual_mm;
  // The least-squares offset o of the model centre from the head centre, head frame, mm.
  cv::Vec3d head_offset_mm{std::nan(""), std::nan(""), std::nan("")};
};

struct LossEval {
  int frames = 0;       // frames after init on the truth timeline
  int lost_frames = 0;  // no pose, or geodesic error > lost_geodesic_deg
  double lost_fraction = std::nan("");
  int events = 0;     // maximal runs of lost frames
  int recovered = 0;  // runs followed by a good frame
  double recover_mean_s = std::nan(""), recover_max_s = std::nan("");
};

// Drift (issue 7): after the widest excursion of the session, how far the pose is from the
// truth once the head is frontal again (true relative rotation below frontal_deg).
struct FrontalReturnEval {
  double excursion_deg = std::nan("");  // the widest true relative rotation after init
  int frames = 0;                       // frontal frames after it, with a pose
  double mean_err_deg = std::nan("");   // their mean geodesic error
};

struct ZoneEval {
  bool available = false;  // both tables name a zone somewhere
  int frames = 0;          // frames after init whose truth has a zone
  int correct = 0;
  double accuracy = std::nan("");
  // Confusion over all frames after init: rows truth, columns estimate; the last label,
  // kNoZone, stands for an empty zone.
  std::vector<std::string> labels;
  std::vector<std::vector<int>> confusion;
};

inline constexpr const char* kNoZone = "(none)";

struct BlinkEval {
  bool available = false;  // the estimate reports eye openness somewhere
  int truth_blinks = 0, estimated_blinks = 0;
  int truth_detected = 0;     // true blinks overlapped by an estimated one
  int estimated_matched = 0;  // estimated blinks overlapping a true one
  double precision = std::nan(""), recall = std::nan("");
};

struct EvalReport {
  int init_frame = -1;  // -1: the pipeline created no model, nothing is scored
  int truth_frames = 0, pose_frames = 0, matched_frames = 0;
  int truth_without_pose = 0, poses_without_truth = 0;
  int frames_after_init = 0, success_frames = 0;
  double success_rate = 0;
  std::vector<BinError> yaw, pitch, roll;
  ErrorStats geodesic_deg;
  TranslationEval translation;
  LossEval loss;
  FrontalReturnEval frontal_return;  // scored only after an excursion >= min_excursion_deg
  ZoneEval zones;
  BlinkEval blinks;
};

}  // namespace gazeflow
