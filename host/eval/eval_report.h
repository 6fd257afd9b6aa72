// What `gazeflow eval` measures (docs/evaluation.md): the thesis Table 7.1 layout plus
// geodesic, translation, robustness, gaze, eye, zone, blink, distraction and fatigue scores,
// and the options behind them.
#pragma once
#include <map>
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
  // Gaze and zones are scored on frames whose true eye_open is at least this (closed eyes
  // have no gaze to measure).
  double eyes_open_at_least = 0.5;
  // DistractionEval: a true and an estimated event match when their times overlap after
  // widening each by this many seconds on both sides.
  double event_match_tolerance_s = 0.5;
  // FatigueEval: PERCLOS compared over consecutive windows of this length (also the
  // analytics' perclos_window_s on both sides, for perclos_high).
  double perclos_window_s = 60.0;
  // A true and an estimated fatigue event match when of the same kind, their onsets within
  // fatigue_onset_tolerance_s and the estimated duration within fatigue_duration_tolerance
  // (a fraction) of the true one.
  double fatigue_onset_tolerance_s = 0.3;
  double fatigue_duration_tolerance = 0.2;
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

// Drift (docs/evaluation.md "Robustness", return_to_frontal): after the widest excursion of the
// session, how far the pose is from the truth once the head is frontal again (true relative
// rotation below frontal_deg).
struct FrontalReturnEval {
  double excursion_deg = std::nan("");  // the widest true relative rotation after init
  int frames = 0;                       // frontal frames after it, with a pose
  double mean_err_deg = std::nan("");   // their mean geodesic error
};

// One zone's share of ZoneEval, over the frames after init with eyes open.
struct ZoneRecall {
  int frames = 0;     // frames whose true zone is this one
  int correct = 0;    // of those, estimated as this zone
  int estimated = 0;  // frames estimated as this zone, whatever the truth (none included)
  double recall = std::nan("");     // correct / frames
  double precision = std::nan("");  // correct / estimated
};

struct ZoneEval {
  bool available = false;  // both tables name a zone somewhere
  int frames = 0;          // frames after init whose truth has a zone, with eyes open
  int correct = 0;
  double accuracy = std::nan("");
  // The same over every frame after init whose truth has a zone, eyes closed included.
  int all_frames = 0, all_correct = 0;
  double accuracy_all_frames = std::nan("");
  // Confusion over all frames after init: rows truth, columns estimate; the last label,
  // kNoZone, stands for an empty zone.
  std::vector<std::string> labels;
  std::vector<std::vector<int>> confusion;
  // Recall and precision of each zone label (kNoZone left out), eyes open only.
  std::map<std::string, ZoneRecall> per_zone;
  // The lowest recall over the zones with at least kMinRecallFrames frames, and its zone
  // ("" and NaN when none has that many): the zone the classifier serves worst.
  double min_recall = std::nan("");
  std::string min_recall_zone;
};

// A zone seen on fewer eyes-open frames than this is too rare for its recall to rank it.
inline constexpr int kMinRecallFrames = 10;

inline constexpr const char* kNoZone = "(none)";

struct BlinkEval {
  bool available = false;  // the estimate reports eye openness somewhere
  int truth_blinks = 0, estimated_blinks = 0;
  int truth_detected = 0;     // true blinks overlapped by an estimated one
  int estimated_matched = 0;  // estimated blinks overlapping a true one
  double precision = std::nan(""), recall = std::nan("");
};

// Angle between the estimated gaze direction (poses.csv gaze_d) and the true one, over the
// frames after init where the estimate has a gaze and the truth has open, unoccluded eyes.
struct GazeEval {
  bool available = false;  // the estimate has a gaze direction somewhere
  ErrorStats error_deg;    // count = frames scored; mean, median, p90, p95 reported
  // Split by poses.csv's gaze_source (eyes, held, head) when that column exists.
  std::map<std::string, ErrorStats> by_source;
  // Split by the true eye-in-head pitch (truth.csv eye_pitch_deg, positive = down):
  // "down" >= +kGazeVerticalDeg, "up" <= -kGazeVerticalDeg, "level" between. The
  // downward zones (phone, dashboard, gps) need the eyes lowered, so a pitch-dependent gaze
  // error shows here before it shows in the overall mean.
  std::map<std::string, ErrorStats> by_vertical;
};

inline constexpr double kGazeVerticalDeg = 8.0;

// Mean |eye_open estimate - truth| over the frames after init where the estimate is known
// (the mean of the eyes it reports).
struct EyeOpenEval {
  bool available = false;
  int frames = 0;
  double mean_abs_err = std::nan("");
};

// Event matching of one kind (DistractionEval).
struct EventMatch {
  std::string kind;
  int truth = 0, found = 0;         // true events; those an estimated event overlaps
  int estimated = 0, invented = 0;  // estimated events; those overlapping no true event
};

// The distraction analytics (engine/analytics) run on the truth and on the estimate over the
// frames after init: PRC, eyes-off-road time, blinks and the events matched by kind.
struct DistractionEval {
  bool available = false;  // the truth names a zone and the estimate has a gaze somewhere
  int frames = 0;
  double prc_truth = std::nan(""), prc_estimate = std::nan(""), prc_diff = std::nan("");
  double eyes_off_road_s_truth = 0, eyes_off_road_s_estimate = 0, eyes_off_road_s_diff = 0;
  int blinks_truth = 0, blinks_estimate = 0;
  // Every kind but blink (BlinkEval scores those) and the fatigue kinds (FatigueEval).
  std::vector<EventMatch> events;
};

// Lid closure (0 open .. 1 shut): the estimate (poses.csv closure, and per eye closure_right,
// closure_left) against truth.csv's, over the frames after init where both are known.
struct ClosureEval {
  int frames_after_init = 0;
  int frames = 0;                 // frames with an estimated closure
  double coverage = std::nan("");  // frames / frames_after_init
  double mean_abs_err = std::nan("");
  int frames_right = 0, frames_left = 0;
  double mean_abs_err_right = std::nan(""), mean_abs_err_left = std::nan("");
};

// One PERCLOS window: P80 (share of known frames with closure >= 0.8) of the truth and of the
// estimate at the window's last frame, from PerclosWindow(window, 0.5); NaN when not judged.
struct PerclosWindowScore {
  double start_s = 0, end_s = 0;  // [start_s, end_s)
  double truth = std::nan(""), estimate = std::nan("");
  double abs_err_points = std::nan("");  // |estimate - truth| x 100
};

struct PerclosEval {
  double window_s = 60;
  std::vector<PerclosWindowScore> windows;  // consecutive, non-overlapping, full windows
  int scored = 0;                           // windows with both sides judged
  double max_abs_err_points = std::nan(""), mean_abs_err_points = std::nan("");
  // Session P80 of the analytics (SessionStatistics::fatigue.perclos), as fractions; diff in
  // points (estimate - truth) x 100.
  double session_truth = std::nan(""), session_estimate = std::nan("");
  double session_diff_points = std::nan("");
};

// Fatigue events of one kind, matched one to one (FatigueEval).
struct FatigueEventMatch {
  std::string kind;
  int truth = 0, estimated = 0;
  int found = 0;  // matched pairs
  double recall = std::nan(""), precision = std::nan("");  // found / truth, found / estimated
};

// The fatigue analytics (engine/analytics) run on the truth and on the estimate over the frames
// after init: closure error, PERCLOS per window and for the session, events matched by kind,
// false alarms per hour.
struct FatigueEval {
  bool available = false;  // the estimate reports a lid closure somewhere
  ClosureEval closure;
  PerclosEval perclos;
  std::vector<FatigueEventMatch> events;  // microsleep, sleep, nod, unresponsive, perclos_high
  // Estimated microsleep, sleep, nod and unresponsive events matching no true event, per hour
  // of the frames after init.
  int false_alarms = 0;
  double hours = 0;
  double false_alarms_per_hour = std::nan("");
};

// One truth frame after init, as the evaluator scored it (for plots: `gazeflow report`).
// Angles are the relative rotations through the same decomposition; NaN where the frame has
// no pose (or, for gaze_err_deg, no scored gaze).
struct EvalFrame {
  int frame = 0;
  double time_s = 0;
  double true_yaw_deg = std::nan(""), true_pitch_deg = std::nan(""), true_roll_deg = std::nan("");
  double est_yaw_deg = std::nan(""), est_pitch_deg = std::nan(""), est_roll_deg = std::nan("");
  double err_deg = std::nan("");       // geodesic
  double gaze_err_deg = std::nan("");  // eyes open, not occluded, with a gaze
  std::string truth_zone;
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
  GazeEval gaze;
  EyeOpenEval eye_open;
  DistractionEval distraction;
  FatigueEval fatigue;
};

}  // namespace gazeflow
