// Whether an output path stays apart from the inputs a command reads: an output folder or file
// that equals, contains or lies inside an input would overwrite or delete it
// (docs/guarantees.md, "Outputs never touch inputs").
#pragma once
#include <string>
#include <vector>

#include "base/status.h"

namespace gazeflow {

// The absolute, normalised form of `path` with symbolic links of its existing part resolved
// (so that "a/../b", "./b" and a link to b all compare equal to b).
std::string resolved_path(const std::string& path);

// True when `inner` is `outer` or lies below it (both resolved first).
bool path_within(const std::string& inner, const std::string& outer);

// An error when `output` equals, contains or lies inside `input`. `output_what` and
// `input_what` name the two in the message ("-o", "the session").
Status check_output_apart(const std::string& output, const std::string& output_what,
                          const std::string& input, const std::string& input_what);

// The same against every input; the first overlap is the error.
Status check_output_apart(const std::string& output, const std::string& output_what,
                          const std::vector<std::string>& inputs, const std::string& input_what);

}  // namespace gazeflow
