// Scores over runs of frames on the truth timeline: tracking losses and the time to
// recover from them, and blink detection precision/recall.
#pragma once
#include <vector>

#include "host/eval/eval_report.h"

namespace gazeflow {

// A maximal run of consecutive timeline indices [first, last].
struct FrameRun {
  int first = 0, last = 0;
};
std::vector<FrameRun> runs_of(const std::vector<bool>& flags);

// time_s[i] and lost[i] per timeline frame (same length). A loss event is a run of lost
// frames; its recovery time is from its first lost frame to the next good frame.
LossEval loss_and_recovery(const std::vector<double>& time_s, const std::vector<bool>& lost);

// truth_open[i], est_open[i] per timeline frame; NaN in the estimate (unknown) counts as
// open. Blinks are runs with eye_open < options.blink_eye_open_below; runs match when they
// overlap after growing by options.blink_match_tolerance_frames. `available` is left false.
BlinkEval blink_scores(const std::vector<double>& truth_open, const std::vector<double>& est_open,
                       const EvalOptions& options);

}  // namespace gazeflow
