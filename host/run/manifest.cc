// Manifest lines -> session directories (glob(3) for patterns).
#include "host/run/manifest.h"

#include <glob.h>

#include <filesystem>
#include <fstream>

namespace gazeflow {

namespace {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

Status read_manifest(const std::string& path, std::vector<std::string>* sessions) {
  namespace fs = std::filesystem;
  std::ifstream in(path);
  if (!in) return Status::Error(path + ": cannot open");
  const fs::path base = fs::path(path).parent_path();
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const std::string entry = trim(line);
    if (entry.empty() || entry[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(n);
    if (entry.find('\0') != std::string::npos)
      return Status::Error(where + ": a NUL byte in the line");
    fs::path p(entry);
    if (p.is_relative() && !base.empty()) p = base / p;
    const std::string full = p.lexically_normal().string();
    if (entry.find_first_of("*?[") == std::string::npos) {
      sessions->push_back(full);
      continue;
    }
    glob_t g{};
    const int rc = ::glob(full.c_str(), GLOB_ONLYDIR, nullptr, &g);
    if (rc == 0) {
      for (size_t i = 0; i < g.gl_pathc; ++i) sessions->push_back(g.gl_pathv[i]);  // sorted
    }
    globfree(&g);
    if (rc == GLOB_NOMATCH) return Status::Error(where + ": no session directory matches " + entry);
    if (rc != 0) return Status::Error(where + ": cannot expand " + entry + " (a read error)");
  }
  if (in.bad()) return Status::Error(path + ": read error");
  return Status::Ok();
}

}  // namespace gazeflow
