// Where `gazeflow report` may write its page: never inside the session it scores, never over
// a file it reads, never over a file that is not a report of its own (docs/guarantees.md).
#pragma once
#include <string>

#include "base/status.h"

namespace gazeflow::report {

// The generator line every page carries in its head; an existing file without it in its
// first bytes is not a gazeflow report.
inline constexpr const char* kGeneratorMeta = "<meta name=\"generator\" content=\"gazeflow report\">";

// An error when `html` lies inside `session_dir` (when given), is one of the data files of
// `dir` (a run's OUT or a batch ROOT), or exists and is not a gazeflow report.
Status check_report_target(const std::string& html, const std::string& dir,
                           const std::string& session_dir);

// Only the last check: `html` is absent or a gazeflow report.
Status check_replaceable_report(const std::string& html);

}  // namespace gazeflow::report
