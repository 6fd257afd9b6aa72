// Output folder names for `gazeflow batch`: ROOT/<session dir basename>, clashing names
// deduplicated with a -2, -3, … suffix in argument order.
#pragma once
#include <string>
#include <vector>

namespace gazeflow {

// "a/s1/" -> "s1"; "." or "/" (no usable basename) -> "session".
std::string session_basename(const std::string& session_dir);
std::vector<std::string> unique_output_names(const std::vector<std::string>& session_dirs);

}  // namespace gazeflow
