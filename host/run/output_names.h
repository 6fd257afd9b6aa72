// Output folder names for `gazeflow batch`: ROOT/<session dir basename>, clashing names
// deduplicated with a -2, -3, … suffix in argument order. A name that would be one of ROOT's
// own bookkeeping entries (or a hidden name) gets a leading '_' first (docs/guarantees.md).
#pragma once
#include <string>
#include <vector>

namespace gazeflow {

// The entries gazeflow itself keeps in a batch ROOT: ROOT/.partial (runs in progress),
// ROOT/slurm (the job files), ROOT/batch.json, ROOT/sessions.csv, ROOT/report.html.
const std::vector<std::string>& reserved_root_names();

// True for a reserved name, and for any name starting with '.' (hidden, and the prefix of
// the run marker and temp files).
bool is_reserved_output_name(const std::string& name);

// "a/s1/" -> "s1"; "." or "/" (no usable basename) -> "session".
std::string session_basename(const std::string& session_dir);
// The output name of each session: its basename, '_' + basename when that is reserved, then
// the suffix of a clash. Never a reserved name.
std::vector<std::string> unique_output_names(const std::vector<std::string>& session_dirs);

}  // namespace gazeflow
