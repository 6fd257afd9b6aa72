// What a session's report is made of: OUT/summary.json, poses.csv and events.csv, and, with the
// session's truth.csv, the evaluator's scores and per-frame errors.
#pragma once
#include <string>
#include <vector>

#include "base/status.h"
#include "engine/analytics/event.h"
#include "host/eval/eval_report.h"
#include "host/io/json.h"
#include "host/io/poses_csv.h"

namespace gazeflow::report {

struct SessionInputOptions {
  // The session directory whose truth.csv is scored; empty: summary.json's "session".
  std::string session;
  bool eval = true;  // false: no evaluation even where truth.csv exists
};

struct SessionInputs {
  std::string out_dir;
  json::Value summary;
  std::vector<PoseRow> poses;
  bool have_events = false;  // events.csv exists (the gaze stage ran)
  std::vector<Event> events;
  bool have_eval = false;
  std::string session_dir;  // where truth.csv was read
  EvalReport eval;
  std::vector<EvalFrame> eval_frames;
  // Why there is no evaluation ("no truth.csv in …"), shown in the report.
  std::string eval_note;
  double frame_period_s = 0;  // median spacing of poses.csv's times (0 with < 2 rows)
};

// Reads OUT. Missing or malformed summary.json or poses.csv is an error naming the file, as is
// a poses.csv with fewer rows than a complete run's summary counts. With an explicit session,
// a truth.csv that is missing or cannot be scored against OUT is an error; with the session
// of summary.json it is a note in the report (and a warning line from the CLI).
Status load_session_inputs(const std::string& out_dir, const SessionInputOptions& options,
                           SessionInputs* in);

}  // namespace gazeflow::report
