// A content snapshot of a folder tree (relative path -> XXH3 of the bytes), for tests that
// check that a command changed, removed or added nothing outside its output.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "host/io/session_fingerprint.h"

namespace gazeflow {

using TreeSnapshot = std::map<std::string, std::string>;  // relative path -> hash ("dir" for folders)

inline TreeSnapshot snapshot_tree(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  TreeSnapshot out;
  std::error_code ec;
  if (!fs::exists(root, ec)) return out;
  for (fs::recursive_directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string rel = fs::relative(it->path(), root, ec).string();
    if (it->is_directory(ec) && !it->is_symlink(ec)) {
      out[rel] = "dir";
      continue;
    }
    uint64_t h = 0;
    int64_t n = 0;
    out[rel] = hash_file(it->path().string(), &h, &n).ok() ? std::to_string(h) + "/" + std::to_string(n)
                                                          : "unreadable";
  }
  return out;
}

// The differences of `after` against `before`, one line each: "changed X", "removed X",
// "added X" (entries below any of `allowed` prefixes are not reported as added or changed).
inline std::vector<std::string> tree_changes(const TreeSnapshot& before, const TreeSnapshot& after,
                                             const std::vector<std::string>& allowed = {}) {
  auto allowed_path = [&](const std::string& p) {
    for (const std::string& a : allowed)
      if (p == a || p.rfind(a + "/", 0) == 0) return true;
    return false;
  };
  std::vector<std::string> out;
  for (const auto& [p, h] : before) {
    const auto it = after.find(p);
    if (it == after.end()) out.push_back("removed " + p);
    else if (it->second != h && !allowed_path(p)) out.push_back("changed " + p);
  }
  for (const auto& [p, h] : after)
    if (!before.count(p) && !allowed_path(p)) out.push_back("added " + p);
  return out;
}

}  // namespace gazeflow
