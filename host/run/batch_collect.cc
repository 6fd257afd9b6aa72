// Merging the per-task batch.json files of a Slurm array, and the cross-session table.
#include "host/run/batch_collect.h"

#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "engine/analytics/event.h"
#include "host/eval/run_output_check.h"
#include "host/io/atomic_file.h"
#include "host/io/file_head.h"
#include "host/io/csv.h"
#include "host/io/json.h"
#include "host/io/output_files.h"
#include "host/io/quote.h"
#include "host/run/complete_output.h"
#include "host/run/manifest.h"
#include "host/run/output_names.h"
#include "host/run/run_options.h"
#include "host/run/session_runner.h"

namespace gazeflow {

namespace {

// The start of sessions.csv's header in every gazeflow version (later ones add columns).
constexpr const char* kSessionsCsvStart = "name,session,status,";

double number(const json::Value* v) { return v && v->is_number() ? v->number : std::nan(""); }

std::string row_of(const BatchEntry& e) {
  std::string r = quote::csv_field(e.name) + "," + quote::csv_field(e.session) + "," + e.status + "," +
                  std::to_string(e.exit_code);
  json::Value sum;
  const bool have = (e.status == "done" || e.status == "skipped" || e.status == "no_face") &&
                    json::parse_file(e.output + "/" + output_files::kSummary, &sum).ok();
  const json::Value* st = have ? sum.find("statistics") : nullptr;
  auto cell = [&](const json::Value* v) {
    r += ',';
    r += csv::num(number(v));
  };
  cell(have ? sum.find("frames") : nullptr);
  cell(have ? sum.find("frames_with_pose") : nullptr);
  cell(have ? sum.find("success_rate_after_init") : nullptr);
  for (const char* k : {"duration_s", "prc", "eyes_off_road_s", "blinks", "blink_rate_per_min"})
    cell(st ? st->find(k) : nullptr);
  const json::Value* counts = st ? st->find("event_counts") : nullptr;
  for (const char* k : event_kind::kAll) cell(counts ? counts->find(k) : nullptr);
  return r;
}

}  // namespace

std::string sessions_csv_header() {
  std::string h =
      "name,session,status,exit_code,frames,frames_with_pose,success_rate_after_init,"
      "duration_s,prc,eyes_off_road_s,blinks,blink_rate_per_min";
  for (const char* k : event_kind::kAll) h += std::string(",events_") + k;
  return h;
}

namespace {

// The run options the job's tasks ran with, rebuilt from job.json's "batch_args" (the
// options gazeflow slurm passed on), as the record summary.json keeps.
Status job_options(const json::Value& job, const std::string& where, RunOptionsRecord* out) {
  const json::Value* list = job.find("batch_args");
  std::map<std::string, std::string> given;
  if (list) {
    const std::set<std::string> flags(run_flag_names().begin(), run_flag_names().end());
    for (size_t i = 0; i < list->array.size(); ++i) {
      const json::Value& a = list->array[i];
      if (a.type != json::Value::Type::kString || a.string.rfind("--", 0) != 0)
        return Status::Error(where + ": 'batch_args' must be --name [value] strings");
      const std::string name = a.string.substr(2);
      if (flags.count(name)) {
        given[name] = "";
      } else if (i + 1 < list->array.size() &&
                 list->array[i + 1].type == json::Value::Type::kString) {
        given[name] = list->array[++i].string;
      } else {
        return Status::Error(where + ": 'batch_args' option --" + name + " has no value");
      }
    }
  }
  RunOptions o;
  Status s = parse_run_options(
      [&](const std::string& k) -> std::optional<std::string> {
        auto it = given.find(k);
        if (it == given.end()) return std::nullopt;
        return it->second;
      },
      &o);
  if (s.ok()) s = load_run_tasks(&o);
  if (!s.ok()) return Status::Error(where + ": " + s.message());
  *out = options_record(o);
  return Status::Ok();
}

}  // namespace

Status collect_slurm_batch(const std::string& root, std::vector<BatchEntry>* entries) {
  namespace fs = std::filesystem;
  const std::string dir = root + "/slurm";
  std::vector<std::string> sessions;
  if (Status s = read_manifest(dir + "/manifest.txt", &sessions); !s.ok())
    return Status::Error(s.message() + " (is " + root + " the -o of a gazeflow slurm job?)");
  json::Value job;
  if (Status s = json::parse_file(dir + "/job.json", &job); !s.ok()) return s;
  const double tasks = number(job.find("tasks"));
  if (std::isnan(tasks) || tasks < 1 || tasks > 100000)
    return Status::Error(dir + "/job.json: key 'tasks' must be a positive count");
  RunOptionsRecord options;
  if (Status s = job_options(job, dir + "/job.json", &options); !s.ok()) return s;
  // ROOT's batch.json and sessions.csv are ours to rewrite only when absent or ours.
  if (Status s = check_replaceable_batch_json(root + "/batch.json"); !s.ok()) return s;
  if (std::error_code ec; fs::exists(root + "/sessions.csv", ec) &&
                          file_first_line(root + "/sessions.csv").rfind(kSessionsCsvStart, 0) != 0)
    return Status::Error(root + "/sessions.csv: exists and is not one gazeflow wrote: not "
                         "overwritten");

  // What the tasks reported, by output name. A task file that exists must parse: a broken
  // one is an error, not a missing task.
  std::map<std::string, BatchEntry> reported;
  for (int i = 0; i < static_cast<int>(tasks); ++i) {
    const std::string path = dir + "/batch-" + std::to_string(i) + ".json";
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;
    json::Value doc;
    if (Status s = json::parse_file(path, &doc); !s.ok()) return s;
    if (const json::Value* list = doc.find("sessions"))
      for (const json::Value& e : list->array) {
        BatchEntry b;
        if (Status s = batch_entry_of(e, path, &b); !s.ok()) return s;
        reported[b.name] = std::move(b);
      }
  }

  // "Done" is checked, not remembered: every session's output is verified now as batch's
  // resume and `gazeflow eval` do (its input unchanged by content, the same options, every
  // row there), whatever its task reported (docs/guarantees.md).
  const std::vector<std::string> names = unique_output_names(sessions);
  entries->clear();
  for (size_t i = 0; i < sessions.size(); ++i) {
    const std::string out = root + "/" + names[i];
    BatchEntry e;
    const auto it = reported.find(names[i]);
    const bool was_reported = it != reported.end();
    if (was_reported) e = it->second;
    e.name = names[i];
    e.session = sessions[i];
    const bool reported_finished =
        was_reported && (e.status == "done" || e.status == "skipped" || e.status == "no_face");
    if (was_reported && !reported_finished) {  // failed or interrupted: as its task said
      entries->push_back(std::move(e));
      continue;
    }
    std::string why;
    json::Value sum;
    if (is_complete_output(sessions[i], out, options, &why, &sum)) {
      BatchEntry checked = e;
      if (Status s = run_numbers_of(sum, out + "/" + output_files::kSummary, &checked); !s.ok())
        return s;
      checked.output = out;
      // As its task reported it (a resubmitted task skips what an earlier one finished),
      // now that it verifies; unreported and verified: done.
      if (!reported_finished) checked.status = "done";
      if (checked.init_frame < 0) checked.status = "no_face";
      checked.exit_code = checked.init_frame < 0 ? 3 : 0;
      checked.error.clear();
      entries->push_back(std::move(checked));
      continue;
    }
    e.output = out;
    e.has_summary = false;
    e.exit_code = 1;
    if (reported_finished) {
      e.status = "stale";
      e.error = why + " (its task finished it, but it no longer holds: submit the job again)";
    } else {
      e.status = "missing";
      e.error = sessions[i] + ": no task finished it (cancelled, failed before its end, or "
                "still running): submit the job again";
    }
    entries->push_back(std::move(e));
  }
  if (Status s = write_batch_json(root + "/batch.json", *entries); !s.ok()) return s;
  std::string csv = sessions_csv_header() + "\n";
  for (const BatchEntry& e : *entries) csv += row_of(e) + "\n";
  return write_file_atomic(root + "/sessions.csv", csv);
}

}  // namespace gazeflow
