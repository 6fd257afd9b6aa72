// Output/input overlap by path components after resolving links.
#include "host/io/path_safety.h"

#include <filesystem>

namespace gazeflow {
namespace fs = std::filesystem;

std::string resolved_path(const std::string& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(fs::path(path), ec);
  if (ec) abs = fs::path(path);
  // weakly_canonical resolves the links of the part that exists and normalises the rest.
  fs::path canon = fs::weakly_canonical(abs, ec);
  if (ec) canon = abs.lexically_normal();
  std::string s = canon.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

bool path_within(const std::string& inner, const std::string& outer) {
  const fs::path in(resolved_path(inner)), out(resolved_path(outer));
  auto i = in.begin();
  for (auto o = out.begin(); o != out.end(); ++o, ++i) {
    if (o->empty()) continue;  // a trailing separator's empty part
    if (i == in.end() || *i != *o) return false;
  }
  return true;
}

Status check_output_apart(const std::string& output, const std::string& output_what,
                          const std::string& input, const std::string& input_what) {
  if (path_within(output, input)) {
    const bool same = resolved_path(output) == resolved_path(input);
    return Status::Error(output_what + " " + output + (same ? " is " : " lies inside ") +
                         input_what + " " + input +
                         ": an output must not be or lie inside an input (choose another)");
  }
  if (path_within(input, output))
    return Status::Error(output_what + " " + output + " contains " + input_what + " " + input +
                         ": writing there could replace the input (choose another)");
  return Status::Ok();
}

Status check_output_apart(const std::string& output, const std::string& output_what,
                          const std::vector<std::string>& inputs, const std::string& input_what) {
  for (const std::string& in : inputs)
    if (Status s = check_output_apart(output, output_what, in, input_what); !s.ok()) return s;
  return Status::Ok();
}

}  // namespace gazeflow
