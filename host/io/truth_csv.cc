// truth.csv reader and row formatter.
#include "host/io/truth_csv.h"

#include <fstream>
#include <istream>

#include "host/io/csv.h"

namespace gazeflow {

#define GAZEFLOW_TRUTH_BASE                                                                \
  "frame,time_s,yaw_deg,pitch_deg,roll_deg,tx_mm,ty_mm,tz_mm,eye_yaw_deg,eye_pitch_deg,"   \
  "eye_open,zone,occluded"
const char* const kTruthBaseHeader = GAZEFLOW_TRUTH_BASE;
const char* const kTruthHeader = GAZEFLOW_TRUTH_BASE ",closure_right,closure_left";
#undef GAZEFLOW_TRUTH_BASE

std::string format_truth_row(const TruthRow& r) {
  using csv::num;
  return std::to_string(r.frame) + "," + num(r.time_s) + "," + num(r.yaw_deg) + "," +
         num(r.pitch_deg) + "," + num(r.roll_deg) + "," + num(r.tx_mm) + "," + num(r.ty_mm) +
         "," + num(r.tz_mm) + "," + num(r.eye_yaw_deg) + "," + num(r.eye_pitch_deg) + "," +
         num(r.eye_open) + "," + r.zone + "," + (r.occluded ? "1" : "0") + "," +
         num(r.closure_right_or_open()) + "," + num(r.closure_left_or_open());
}

Status read_truth_csv(const std::string& path, std::vector<TruthRow>* rows) {
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  return read_truth_csv(in, path, rows);
}

Status read_truth_csv(std::istream& in, const std::string& path, std::vector<TruthRow>* rows) {
  std::string line;
  if (!std::getline(in, line)) return Status::Error(path + ": empty file");
  const auto header = csv::split(line);
  const auto expected = csv::split(kTruthBaseHeader);
  const auto names = csv::split(kTruthHeader);  // the appended columns included
  if (header.size() < expected.size() ||
      !std::equal(expected.begin(), expected.end(), header.begin()))
    return Status::Error(path + ": header must start with '" + kTruthBaseHeader + "'");
  // Files written before the closure columns end at `occluded`.
  const bool has_closure = header.size() >= names.size() &&
                           std::equal(names.begin(), names.end(), header.begin());
  rows->clear();
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto f = csv::split(line);
    const std::string where = path + ":" + std::to_string(lineno) + ": ";
    if (f.size() < expected.size())
      return Status::Error(where + "expected " + std::to_string(expected.size()) + " columns");
    double v[11];
    for (int i = 0; i < 11; ++i) {
      auto x = csv::parse(f[i]);
      if (!x) return Status::Error(where + "bad number in column '" + expected[i] + "'");
      v[i] = *x;
    }
    TruthRow r;
    const auto frame = csv::parse_count(f[0]);
    if (!frame) return Status::Error(where + "column 'frame' must be a whole number >= 0");
    r.frame = *frame;
    r.time_s = v[1];
    r.yaw_deg = v[2], r.pitch_deg = v[3], r.roll_deg = v[4];
    r.tx_mm = v[5], r.ty_mm = v[6], r.tz_mm = v[7];
    r.eye_yaw_deg = v[8], r.eye_pitch_deg = v[9], r.eye_open = v[10];
    r.zone = f[11];
    r.occluded = f[12] == "1";
    r.closure_right = r.closure_left = 1 - r.eye_open;
    if (has_closure && f.size() >= names.size()) {
      double* cols[2] = {&r.closure_right, &r.closure_left};
      for (int i = 0; i < 2; ++i) {
        const std::string& cell = f[expected.size() + i];
        if (cell.empty()) continue;  // not given: 1 - eye_open
        auto x = csv::parse(cell);
        if (!x) return Status::Error(where + "bad number in column '" + names[expected.size() + i] + "'");
        *cols[i] = *x;
      }
    }
    rows->push_back(std::move(r));
  }
  return Status::Ok();
}

}  // namespace gazeflow
