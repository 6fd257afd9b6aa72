// Report target checks: path overlap with the inputs, and what an existing file is.
#include "host/report/report_target.h"

#include <filesystem>

#include "host/io/file_head.h"
#include "host/io/output_files.h"
#include "host/io/path_safety.h"

namespace gazeflow::report {
namespace fs = std::filesystem;

namespace {

// The head of a page: the generator line comes within its first few hundred bytes.
constexpr size_t kHeadBytes = 1024;

}  // namespace

Status check_replaceable_report(const std::string& html) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(html, ec);
  if (!fs::exists(st)) return Status::Ok();
  if (!fs::is_regular_file(st))
    return Status::Error(html + ": exists and is not a file gazeflow wrote: not overwritten");
  if (file_head(html, kHeadBytes).find(kGeneratorMeta) == std::string::npos)
    return Status::Error(html + ": exists and is not a gazeflow report: not overwritten "
                         "(choose another -o)");
  return Status::Ok();
}

Status check_report_target(const std::string& html, const std::string& dir,
                           const std::string& session_dir) {
  if (!session_dir.empty())
    if (Status s = check_output_apart(html, "-o", session_dir, "the session"); !s.ok()) return s;
  const std::string target = resolved_path(html);
  for (const char* name : {output_files::kPoses, output_files::kEvents, output_files::kSummary,
                           output_files::kEval, output_files::kOpenFace, "batch.json",
                           "sessions.csv"})
    if (target == resolved_path(dir + "/" + name))
      return Status::Error("-o " + html + " is " + name +
                           ", which the report reads: choose another -o");
  return check_replaceable_report(html);
}

}  // namespace gazeflow::report
