// poses.csv writer (row by row, flushed) and reader (for the evaluator).
#include "host/io/poses_csv.h"

#include <fstream>

#include "host/io/csv.h"

namespace gazeflow {

const char* const kPosesHeader =
    "frame,time_s,success,confidence,yaw_deg,pitch_deg,roll_deg,tx_mm,ty_mm,tz_mm,"
    "n_features,n_inliers,reproj_px,gaze_ox,gaze_oy,gaze_oz,gaze_dx,gaze_dy,gaze_dz,"
    "eye_open_right,eye_open_left,zone";
const char* const kPosesExtraHeader =
    "gaze_source,eye_yaw_deg,eye_pitch_deg,closure_right,closure_left,closure,state";

std::string format_pose_row(const PoseRow& r) {
  using csv::num;
  std::string s = std::to_string(r.frame) + "," + num(r.time_s) + "," + (r.success ? "1" : "0");
  auto add = [&](double v) { s += ","; if (r.success) s += num(v); };
  add(r.confidence);
  add(r.yaw_deg), add(r.pitch_deg), add(r.roll_deg);
  add(r.tx_mm), add(r.ty_mm), add(r.tz_mm);
  s += "," + std::to_string(r.n_features) + "," + std::to_string(r.n_inliers);
  add(r.reproj_px);
  for (double v : r.gaze_o) add(v);
  for (double v : r.gaze_d) add(v);
  add(r.eye_open_right), add(r.eye_open_left);
  s += "," + r.zone;
  s += "," + r.gaze_source;
  add(r.eye_yaw_deg), add(r.eye_pitch_deg);
  add(r.closure_right), add(r.closure_left), add(r.closure);
  s += "," + r.state;
  return s;
}

Status read_poses_csv(const std::string& path, std::vector<PoseRow>* rows) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  return read_poses_csv(in, path, rows);
}

Status read_poses_csv(std::istream& in, const std::string& path, std::vector<PoseRow>* rows) {
  std::string line;
  if (!std::getline(in, line)) return Status::Error(path + ": empty file");
  const auto header = csv::split(line);
  const auto expected = csv::split(kPosesHeader);
  auto names = expected;  // every column's name, the appended ones included
  for (const auto& n : csv::split(kPosesExtraHeader)) names.push_back(n);
  if (header.size() < expected.size() ||
      !std::equal(expected.begin(), expected.end(), header.begin()))
    return Status::Error(path + ": header must start with '" + kPosesHeader + "'");
  rows->clear();
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto f = csv::split(line);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (f.size() < expected.size())
      return Status::Error(where + "expected " + std::to_string(expected.size()) + " columns");
    auto req = [&](int i, double* out) -> Status {
      auto x = csv::parse(f[i]);
      if (!x) return Status::Error(where + "bad number in column '" + names[i] + "'");
      *out = *x;
      return Status::Ok();
    };
    auto opt = [&](int i, double* out) -> Status {
      if (f[i].empty()) { *out = kNoValue; return Status::Ok(); }
      return req(i, out);
    };
    PoseRow r;
    double v;
    Status s;
    // Whole numbers: a huge or fractional one must not be converted to int.
    auto count = [&](int i, int* out) -> Status {
      auto x = csv::parse_count(f[i]);
      if (!x) return Status::Error(where + "column '" + names[i] + "' must be a whole number >= 0");
      *out = *x;
      return Status::Ok();
    };
    if (!(s = count(0, &r.frame))) return s;
    if (!(s = req(1, &r.time_s))) return s;
    if (!(s = req(2, &v))) return s;
    r.success = v != 0;
    double* cols[] = {&r.confidence, &r.yaw_deg, &r.pitch_deg, &r.roll_deg,
                      &r.tx_mm, &r.ty_mm, &r.tz_mm};
    for (int i = 0; i < 7; ++i)
      if (!(s = opt(3 + i, cols[i]))) return s;
    if (!(s = count(10, &r.n_features))) return s;
    if (!(s = count(11, &r.n_inliers))) return s;
    if (!(s = opt(12, &r.reproj_px))) return s;
    for (int i = 0; i < 3; ++i)
      if (!(s = opt(13 + i, &r.gaze_o[i]))) return s;
    for (int i = 0; i < 3; ++i)
      if (!(s = opt(16 + i, &r.gaze_d[i]))) return s;
    if (!(s = opt(19, &r.eye_open_right))) return s;
    if (!(s = opt(20, &r.eye_open_left))) return s;
    r.zone = f[21];
    if (f.size() >= expected.size() + 3 && header.size() >= expected.size() + 3 &&
        header[22] == "gaze_source") {
      r.gaze_source = f[22];
      if (!(s = opt(23, &r.eye_yaw_deg))) return s;
      if (!(s = opt(24, &r.eye_pitch_deg))) return s;
      // Files written before the closure and state columns end here.
      if (f.size() >= expected.size() + 7 && header.size() >= expected.size() + 7 &&
          header[25] == "closure_right") {
        if (!(s = opt(25, &r.closure_right))) return s;
        if (!(s = opt(26, &r.closure_left))) return s;
        if (!(s = opt(27, &r.closure))) return s;
        r.state = f[28];
      }
    }
    if (r.success && (std::isnan(r.yaw_deg) || std::isnan(r.pitch_deg) || std::isnan(r.roll_deg)))
      return Status::Error(where + "success=1 but a rotation column is empty");
    rows->push_back(std::move(r));
  }
  return Status::Ok();
}

Status PosesWriter::open(const std::string& path) {
  return file_.open(path, std::string(kPosesHeader) + ',' + kPosesExtraHeader);
}

Status PosesWriter::write(const PoseRow& r) { return file_.append(format_pose_row(r)); }

}  // namespace gazeflow
