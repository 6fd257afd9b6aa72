// truth.csv (docs/formats.md), written by the simulator and read by the evaluator.
#pragma once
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
};

extern const char* const kTruthHeader;

std::string format_truth_row(const TruthRow& r);
// Reads the whole table; errors name the file, the line and the column.
Status read_truth_csv(const std::string& path, std::vector<TruthRow>* rows);
// The same from a stream; `name` stands for the file in the errors.
Status read_truth_csv(std::istream& in, const std::string& name, std::vector<TruthRow>* rows);

}  // namespace gazeflow
