// poses.csv (docs/formats.md): one row per frame, written and flushed as frames complete.
#pragma once
#include <cmath>
#include <istream>
#include <limits>
#include <string>
#include <vector>

#include "base/status.h"
#include "host/io/row_file.h"

namespace gazeflow {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();  // clang: std::nan is not constexpr

struct PoseRow {
  int frame = 0;
  double time_s = 0;
  bool success = false;
  double confidence = kNoValue;
  double yaw_deg = kNoValue, pitch_deg = kNoValue, roll_deg = kNoValue;
  double tx_mm = kNoValue, ty_mm = kNoValue, tz_mm = kNoValue;
  int n_features = 0, n_inliers = 0;
  double reproj_px = kNoValue;
  double gaze_o[3] = {kNoValue, kNoValue, kNoValue};
  double gaze_d[3] = {kNoValue, kNoValue, kNoValue};
  double eye_open_right = kNoValue, eye_open_left = kNoValue;
  std::string zone;
  // Columns gazeflow adds after the contract's (docs/formats.md "poses.csv"): where the gaze
  // came from (eyes, held, head, empty) and the estimated eye-in-head angles; the lid
  // closure per eye and combined (0 open .. 1 shut); the driver state (docs/analytics.md).
  std::string gaze_source;
  double eye_yaw_deg = kNoValue, eye_pitch_deg = kNoValue;
  double closure_right = kNoValue, closure_left = kNoValue, closure = kNoValue;
  std::string state;
};

// The contract's 22 columns (docs/formats.md); readers accept files that end there.
extern const char* const kPosesHeader;
// The columns gazeflow appends after them.
extern const char* const kPosesExtraHeader;

std::string format_pose_row(const PoseRow& r);
Status read_poses_csv(const std::string& path, std::vector<PoseRow>* rows);
// The same from a stream; `name` stands for the file in the errors.
Status read_poses_csv(std::istream& in, const std::string& name, std::vector<PoseRow>* rows);

// Appends whole rows to poses.csv (RowFile), so an interrupted run keeps what it wrote and a
// failed write never leaves half a row.
class PosesWriter {
 public:
  Status open(const std::string& path);
  Status write(const PoseRow& r);
  Status close() { return file_.close(); }
  const std::string& path() const { return file_.path(); }

 private:
  RowFile file_;
};

}  // namespace gazeflow
