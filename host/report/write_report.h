// Writing report.html files: one session's (OUT/report.html by default) and a batch's
// overview with the report of each finished session (docs/report.md).
#pragma once
#include <functional>
#include <string>

#include "base/status.h"
#include "host/report/session_inputs.h"

namespace gazeflow::report {

struct WriteStats {
  size_t bytes = 0;      // of the file written (the overview, for a batch)
  int sessions = 0;      // session reports written
  double seconds = 0;    // wall time, reading included
  std::string note;      // the session's eval_note (why there is no evaluation), if any
};

// Reads OUT and writes `html_path` atomically (a temporary file renamed).
Status write_session_report(const std::string& out_dir, const SessionInputOptions& options,
                            const std::string& html_path, WriteStats* stats);

// Reads ROOT/batch.json; writes ROOT/NAME/report.html for each finished session (done, skipped,
// no_face), then the overview at `html_path`. A session's report that cannot be written is an
// error naming it; `progress` hears each session's name as it starts.
Status write_batch_report(const std::string& root, const SessionInputOptions& options,
                          const std::string& html_path, WriteStats* stats,
                          const std::function<void(const std::string&)>& progress = {});

}  // namespace gazeflow::report
