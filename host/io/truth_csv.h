// truth.csv (docs/formats.md), written by the simulator and read by the evaluator.
#pragma once
#include <cmath>
#include <istream>
#include <string>
#include <vector>

#include "base/status.h"

namespace gazeflow {

struct TruthRow {
  int frame = 0;
  double time_s = 0;
  double yaw_deg = 0, pitch_deg = 0, roll_deg = 0;  // head frame -> right camera, absolute
  double tx_mm = 0, ty_mm = 0, tz_mm = 0;           // head centre in the right camera frame
  double eye_yaw_deg = 0, eye_pitch_deg = 0;        // eye-in-head direction
  double eye_open = 1;                              // 0..1
  std::string zone;                                 // empty when the gaze hits no zone
  bool occluded = false;
  // Lid closure of the subject's own right and left eye, 0 open .. 1 shut (appended columns).
  // NaN = not given: the writer then writes 1 - eye_open, and the reader fills 1 - eye_open
  // for files without the columns (or with the cells empty), so rows read are always set.
  double closure_right = NAN, closure_left = NAN;

  double closure_right_or_open() const { return std::isnan(closure_right) ? 1 - eye_open : closure_right; }
  double closure_left_or_open() const { return std::isnan(closure_left) ? 1 - eye_open : closure_left; }
  // Mean closure of both eyes.
  double closure() const { return 0.5 * (closure_right_or_open() + closure_left_or_open()); }
};

// Every column, the appended closure columns included: what the writers write.
extern const char* const kTruthHeader;
// The first columns, which every truth.csv must start with (files written before the closure
// columns end there).
extern const char* const kTruthBaseHeader;

std::string format_truth_row(const TruthRow& r);
// Reads the whole table; errors name the file, the line and the column. The closure columns
// are read only when the header names them (after `occluded`).
Status read_truth_csv(const std::string& path, std::vector<TruthRow>* rows);
// The same from a stream; `name` stands for the file in the errors.
Status read_truth_csv(std::istream& in, const std::string& name, std::vector<TruthRow>* rows);

}  // namespace gazeflow
