// Output directory checks: complete, current, consistent.
#include "host/eval/run_output_check.h"

#include <cmath>
#include <filesystem>

#include "host/io/json.h"
#include "host/io/output_files.h"
#include "host/io/session_fingerprint.h"

namespace gazeflow {

namespace {

bool read_int(const json::Value* v, int* out) {
  if (!v || !v->is_number() || v->number != std::floor(v->number) || std::fabs(v->number) > 1e9)
    return false;
  *out = static_cast<int>(v->number);
  return true;
}

}  // namespace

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

  RunOutputInfo r;
  if (!read_int(doc.find("frames"), &r.frames) || r.frames < 0)
    return Status::Error(path + ": key 'frames' must be a non-negative integer");
  const json::Value* init = doc.find("init_frame");
  if (!init) return Status::Error(path + ": missing key 'init_frame'");
  if (init->is_null()) {
    r.init_frame = -1;
  } else if (!read_int(init, &r.init_frame)) {
    return Status::Error(path + ": key 'init_frame' must be an integer or null");
  }
  if (r.init_frame < 0) r.init_frame = -1;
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
