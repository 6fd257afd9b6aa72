// Gaze scores: the true gaze direction of a truth row, the angle to the estimated one
// (GazeEval, split by gaze source and by the true eye pitch), and the eye-openness error
// (EyeOpenEval).
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "host/eval/eval_report.h"
#include "host/io/truth_csv.h"

namespace gazeflow {

// R_head · Ry(eye_yaw)·Rx(eye_pitch)·(0,0,-1), R_head = Ry(yaw)·Rx(pitch)·Rz(roll): absolute,
// right camera frame, unit.
cv::Vec3d true_gaze_direction(const TruthRow& t);
// Angle in degrees between two non-zero directions (NaN when either is zero or not finite).
double direction_angle_deg(const cv::Vec3d& a, const cv::Vec3d& b);

struct GazeErrorSample {
  double error_deg = 0;
  std::string source;  // poses.csv gaze_source; "" when the column is absent
  double true_eye_pitch_deg = std::nan("");  // truth.csv eye_pitch_deg, positive = down
};
// "down", "level" or "up" for a true eye-in-head pitch (GazeEval::by_vertical); nullptr for NaN.
const char* gaze_vertical(double eye_pitch_deg);
// The sources split is filled only for samples that name one; by_vertical always has "down",
// "level" and "up" (count 0 when empty) and leaves out samples with a NaN pitch. `available` is
// left false.
GazeEval gaze_scores(const std::vector<GazeErrorSample>& samples);

// est_open[i] NaN = unknown (not scored). `available` is left false.
EyeOpenEval eye_open_error(const std::vector<double>& truth_open,
                           const std::vector<double>& est_open);

}  // namespace gazeflow
