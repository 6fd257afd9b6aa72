// Output directory checks: complete, current, consistent.
#include "host/eval/run_output_check.h"

#include <filesystem>

#include "host/io/json.h"
#include "host/io/output_files.h"
#include "host/io/session_fingerprint.h"

namespace gazeflow {

namespace {

// The counters of summary.json besides frames and init_frame that tools read back (batch.json,
// the report), checked with the run's timing: one out of range means a hand-edited file.
constexpr const char* kCounts[] = {"frames_with_pose", "missing_frames", "models_built", "losses",
                                   "reacquired"};
constexpr const char* kStatisticsCounts[] = {"frames", "valid_frames", "blinks"};

}  // namespace

Status check_summary_numbers(const json::Value& summary, const std::string& path) {
  int n = 0;
  if (Status s = json::get_int(summary, "frames", json::kFrameCount, path, &n); !s.ok()) return s;
  if (const json::Value* init = summary.find("init_frame"); init && !init->is_null())
    if (Status s = json::get_int(summary, "init_frame", json::kFrameOrNone, path, &n); !s.ok())
      return s;
  for (const char* key : kCounts)
    if (Status s = json::get_int(summary, key, json::kCount, path, &n); !s.ok()) return s;
  double t = 0;
  if (Status s = json::get_real(summary, "wall_s", json::kSeconds, path, &t); !s.ok()) return s;
  if (Status s = json::get_real(summary, "fps", json::kRate, path, &t); !s.ok()) return s;
  // The distraction statistics' counts, which the batch report adds up (docs/analytics.md).
  const json::Value* st = summary.find("statistics");
  if (!st || !st->is_object()) return Status::Ok();
  const std::string in_st = path + ": statistics";
  for (const char* key : kStatisticsCounts)
    if (Status s = json::get_int(*st, key, json::kCount, in_st, &n); !s.ok()) return s;
  if (const json::Value* events = st->find("event_counts"); events && events->is_object())
    for (const auto& [kind, count] : events->object)
      if (Status s = json::get_int(*events, kind, json::kCount, in_st + ": event_counts", &n);
          !s.ok())
        return s;
  return Status::Ok();
}

Status check_run_summary(const std::string& session_dir, const std::string& out_dir,
                         RunOutputInfo* info) {
  namespace fs = std::filesystem;
  const std::string path = out_dir + "/" + output_files::kSummary;
  const std::string redo = "; run `gazeflow run " + session_dir + " -o " + out_dir + "` again";
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    if (fs::exists(out_dir + "/" + output_files::kRunMarker, ec))
      return Status::Error(path + ": missing: the run into " + out_dir +
                           " did not finish (it was killed, or is still running: " +
                           output_files::kRunMarker + " is there)" + redo);
    return Status::Error(path + ": cannot open");
  }
  json::Value doc;
  if (Status s = json::parse_file(path, &doc); !s.ok()) return s;
  if (const json::Value* v = doc.find("interrupted"))
    return Status::Error(path + ": the run was interrupted (" + v->string + ") and covers " +
                         "only part of the session" + redo);
  if (const json::Value* v = doc.find("error"))
    return Status::Error(path + ": the run stopped on an error (" + v->string + ")" + redo);

  const json::Value* input = doc.find("input");
  const json::Value* recorded = input ? input->find("fingerprint") : nullptr;
  if (!recorded || recorded->type != json::Value::Type::kString)
    return Status::Error(path + ": no input fingerprint (written by an older gazeflow)" + redo);
  SessionFingerprint now;
  if (Status s = fingerprint_session(session_dir, &now); !s.ok()) return s;
  if (recorded->string != now.hash)
    return Status::Error(path + ": made from other input than " + session_dir +
                         " has now (fingerprint " + recorded->string + ", the session's " +
                         now.hash + ": rig.yml, zones.yml or the frames differ)" + redo);

  if (Status s = check_summary_numbers(doc, path); !s.ok()) return s;
  RunOutputInfo r;
  if (!doc.find("frames")) return Status::Error(path + ": missing key 'frames'");
  (void)json::get_int(doc, "frames", json::kFrameCount, path, &r.frames);
  const json::Value* init = doc.find("init_frame");
  if (!init) return Status::Error(path + ": missing key 'init_frame'");
  (void)json::get_int(doc, "init_frame", json::kFrameOrNone, path, &r.init_frame);  // null: -1
  *info = r;
  return Status::Ok();
}

Status check_pose_rows(const std::string& out_dir, const RunOutputInfo& info, size_t rows) {
  if (rows == static_cast<size_t>(info.frames)) return Status::Ok();
  return Status::Error(out_dir + "/" + output_files::kPoses + ": has " + std::to_string(rows) +
                       " rows but " + output_files::kSummary + " says " +
                       std::to_string(info.frames) +
                       " frames: the two files are not from the same run");
}

}  // namespace gazeflow
