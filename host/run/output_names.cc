// Unique per-session output folder names.
#include "host/run/output_names.h"

#include <filesystem>
#include <set>

namespace gazeflow {

std::string session_basename(const std::string& session_dir) {
  std::filesystem::path p(session_dir);
  while (!p.empty() && p.filename().empty() && p != p.root_path()) p = p.parent_path();
  std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..") {
    // "." and ".." name the folder by where they are: use the absolute path's last part.
    std::error_code ec;
    const auto abs = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
    name = abs.filename().string();
  }
  return name.empty() || name == "." || name == ".." ? "session" : name;
}

std::vector<std::string> unique_output_names(const std::vector<std::string>& session_dirs) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (const auto& d : session_dirs) {
    const std::string base = session_basename(d);
    std::string name = base;
    for (int k = 2; used.count(name); ++k) name = base + "-" + std::to_string(k);
    used.insert(name);
    out.push_back(name);
  }
  return out;
}

}  // namespace gazeflow
