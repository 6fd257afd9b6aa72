// Loading a session's outputs (and its ground truth) for the report.
#include "host/report/session_inputs.h"

#include <algorithm>
#include <filesystem>

#include "host/eval/evaluator.h"
#include "host/eval/run_output_check.h"
#include "host/io/csv.h"
#include "host/io/events_csv.h"
#include "host/io/output_files.h"

namespace gazeflow::report {
namespace {

namespace fs = std::filesystem;

double median_period(const std::vector<PoseRow>& rows) {
  std::vector<double> d;
  for (size_t i = 1; i < rows.size(); ++i) d.push_back(rows[i].time_s - rows[i - 1].time_s);
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return std::max(d[d.size() / 2], 0.0);
}

// The run is complete: summary.json was written at its end, not by an interrupted or failed run.
bool complete(const json::Value& summary) {
  return !summary.find("interrupted") && !summary.find("error");
}

}  // namespace

Status load_session_inputs(const std::string& out_dir, const SessionInputOptions& options,
                           SessionInputs* in) {
  *in = SessionInputs{};
  in->out_dir = out_dir;
  std::error_code ec;
  const bool is_dir = fs::is_directory(out_dir, ec);
  if (ec) return Status::Error(out_dir + ": " + ec.message());
  if (!is_dir) return Status::Error(out_dir + ": not a directory");
  const std::string summary = out_dir + "/" + output_files::kSummary;
  const bool have_summary = fs::exists(summary, ec);
  if (ec) return Status::Error(summary + ": " + ec.message());
  if (!have_summary)
    return Status::Error(summary + ": missing (is " + out_dir +
                         " the -o of a finished gazeflow run?)");
  if (Status s = json::parse_file(summary, &in->summary); !s.ok()) return s;
  if (!in->summary.is_object()) return Status::Error(summary + ": not a JSON object");
  if (Status s = read_poses_csv(out_dir + "/" + output_files::kPoses, &in->poses); !s.ok())
    return s;
  // The report's tables and timeline read these counts (init_frame as an int).
  if (Status s = check_summary_numbers(in->summary, summary); !s.ok()) return s;
  const json::Value* frames = in->summary.find("frames");
  if (complete(in->summary) && frames &&
      static_cast<double>(in->poses.size()) != frames->number)
    return Status::Error(out_dir + "/" + output_files::kPoses + ": " +
                         std::to_string(in->poses.size()) + " rows, but summary.json counts " +
                         csv::num(frames->number) +
                         " frames: the run must be redone");
  in->frame_period_s = median_period(in->poses);
  const std::string events = out_dir + "/" + output_files::kEvents;
  // A file that cannot even be looked at is an error, not "the gaze stage was off".
  const bool have_events = fs::exists(events, ec);
  if (ec) return Status::Error(events + ": " + ec.message());
  if (have_events) {
    if (Status s = read_events_csv(events, &in->events); !s.ok()) return s;
    in->have_events = true;
  }

  if (!options.eval) {
    in->eval_note = "evaluation not asked for (--no-eval)";
    return Status::Ok();
  }
  const bool explicit_session = !options.session.empty();
  std::string session = options.session;
  if (!explicit_session)
    if (const json::Value* v = in->summary.find("session");
        v && v->type == json::Value::Type::kString)
      session = v->string;
  if (session.empty()) {
    in->eval_note = "no evaluation: summary.json names no session (pass --session DIR)";
    return Status::Ok();
  }
  if (!explicit_session && !fs::is_directory(session, ec)) {
    // summary.json keeps the path as typed, which may be relative to another directory.
    in->eval_note = "no evaluation: the session " + session +
                    " named in summary.json is not found from here (pass --session DIR)";
    return Status::Ok();
  }
  const bool have_truth = fs::exists(session + "/truth.csv", ec);
  if (ec) return Status::Error(session + "/truth.csv: " + ec.message());
  if (!have_truth) {
    if (explicit_session) return Status::Error(session + "/truth.csv: missing");
    in->eval_note = "no evaluation: " + session + " has no truth.csv";
    return Status::Ok();
  }
  in->session_dir = session;
  if (Status s = score_run_output(session, out_dir, EvalOptions{}, &in->poses, &in->eval,
                                  &in->eval_frames);
      !s.ok()) {
    if (explicit_session) return s;
    in->eval_note = "no evaluation: " + s.message();
    in->eval_frames.clear();
    return Status::Ok();
  }
  in->have_eval = true;
  return Status::Ok();
}

}  // namespace gazeflow::report
