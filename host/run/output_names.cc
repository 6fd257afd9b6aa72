// Unique per-session output folder names that never collide with ROOT's bookkeeping.
#include "host/run/output_names.h"

#include <algorithm>
#include <filesystem>
#include <set>

namespace gazeflow {

const std::vector<std::string>& reserved_root_names() {
  static const std::vector<std::string> names = {".partial", "slurm", "batch.json",
                                                 "sessions.csv", "report.html"};
  return names;
}

bool is_reserved_output_name(const std::string& name) {
  if (!name.empty() && name[0] == '.') return true;
  const auto& r = reserved_root_names();
  return std::find(r.begin(), r.end(), name) != r.end();
}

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
    std::string base = session_basename(d);
    // "_" keeps the name recognisable; a hidden or bookkeeping name never reaches ROOT.
    if (is_reserved_output_name(base)) base = "_" + base;
    std::string name = base;
    for (int k = 2; used.count(name); ++k) name = base + "-" + std::to_string(k);
    used.insert(name);
    out.push_back(name);
  }
  return out;
}

}  // namespace gazeflow
