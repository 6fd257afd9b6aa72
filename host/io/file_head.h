// The first bytes or the first line of a file: how gazeflow tells a file it wrote (by its
// header or generator line) from a file of the user's by the same name (docs/guarantees.md).
#pragma once
#include <cstddef>
#include <string>

namespace gazeflow {

// Up to `max_bytes` from the start of `path`; "" when it cannot be read.
std::string file_head(const std::string& path, size_t max_bytes);
// The first line of `path` without its newline; "" when it cannot be read.
std::string file_first_line(const std::string& path);

}  // namespace gazeflow
