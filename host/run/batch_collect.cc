// Merging the per-task batch.json files of a Slurm array, and the cross-session table.
#include "host/run/batch_collect.h"

#include <filesystem>
#include <map>

#include "engine/analytics/event.h"
#include "host/eval/run_output_check.h"
#include "host/io/atomic_file.h"
#include "host/io/csv.h"
#include "host/io/json.h"
#include "host/io/output_files.h"
#include "host/run/manifest.h"
#include "host/run/output_names.h"

namespace gazeflow {

namespace {

double number(const json::Value* v) { return v && v->is_number() ? v->number : std::nan(""); }

// RFC 4180 quoting where a field needs it (paths may hold commas); pandas reads it.
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

std::string row_of(const BatchEntry& e) {
  std::string r = field(e.name) + "," + field(e.session) + "," + e.status + "," +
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
        BatchEntry b = batch_entry_of(e);
        reported[b.name] = std::move(b);
      }
  }

  const std::vector<std::string> names = unique_output_names(sessions);
  entries->clear();
  for (size_t i = 0; i < sessions.size(); ++i) {
    const std::string out = root + "/" + names[i];
    if (auto it = reported.find(names[i]); it != reported.end()) {
      entries->push_back(it->second);
      continue;
    }
    BatchEntry e;
    e.name = names[i];
    e.session = sessions[i];
    e.output = out;
    RunOutputInfo info;
    if (check_run_summary(sessions[i], out, &info).ok()) {
      json::Value sum;
      if (Status s = json::parse_file(out + "/" + output_files::kSummary, &sum); !s.ok()) return s;
      e.status = info.init_frame < 0 ? "no_face" : "done";
      e.exit_code = info.init_frame < 0 ? 3 : 0;
      e.has_summary = true;
      e.frames = info.frames;
      e.frames_with_pose = static_cast<int>(number(sum.find("frames_with_pose")));
      e.init_frame = info.init_frame;
      e.wall_s = number(sum.find("wall_s"));
      e.fps = number(sum.find("fps"));
    } else {
      e.status = "missing";
      e.exit_code = 1;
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
