// The checks of `gazeflow eval` (check_run_summary) plus the options and the row files.
#include "host/run/complete_output.h"

#include <filesystem>
#include <fstream>

#include "host/eval/run_output_check.h"
#include "host/io/output_files.h"

namespace gazeflow {

namespace {

// Lines after the header; -1 when the file cannot be read.
long data_rows(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return -1;
  long lines = 0;
  char buf[1 << 16];
  bool last_newline = true;
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    const std::streamsize n = in.gcount();
    for (std::streamsize i = 0; i < n; ++i) lines += buf[i] == '\n';
    last_newline = buf[n - 1] == '\n';
  }
  if (in.bad()) return -1;
  if (!last_newline) return -1;  // a cut row: not a finished file
  return lines - 1;
}

}  // namespace

json::Value options_json(const RunOptionsRecord& o) {
  json::JsonWriter w(0);
  write_options_json(w, o);
  json::Value v;
  // Our own writer's output always parses; were it not to, the null never equals a
  // recorded object, and the session is run again.
  if (!json::parse(w.str(), &v).ok()) return json::Value();
  return v;
}

bool is_complete_output(const std::string& session_dir, const std::string& out_dir,
                        const RunOptionsRecord& options, std::string* why,
                        json::Value* summary) {
  RunOutputInfo info;
  if (Status s = check_run_summary(session_dir, out_dir, &info); !s.ok()) {
    *why = s.message();
    return false;
  }
  json::Value doc;
  if (Status s = json::parse_file(out_dir + "/" + output_files::kSummary, &doc); !s.ok()) {
    *why = s.message();
    return false;
  }
  const json::Value* recorded = doc.find("options");
  if (!recorded || !(*recorded == options_json(options))) {
    *why = out_dir + "/" + output_files::kSummary + ": made with other options";
    return false;
  }
  const long rows = data_rows(out_dir + "/" + output_files::kPoses);
  if (rows < 0 || rows != info.frames) {
    *why = out_dir + "/" + output_files::kPoses + ": not the summary's " +
           std::to_string(info.frames) + " rows";
    return false;
  }
  std::error_code ec;
  if (options.gaze && !std::filesystem::exists(out_dir + "/" + output_files::kEvents, ec)) {
    *why = out_dir + "/" + output_files::kEvents + ": missing";
    return false;
  }
  if (options.export_format == "openface" &&
      data_rows(out_dir + "/" + output_files::kOpenFace) != info.frames) {
    *why = out_dir + "/" + output_files::kOpenFace + ": not the summary's rows";
    return false;
  }
  *summary = std::move(doc);
  return true;
}

}  // namespace gazeflow
