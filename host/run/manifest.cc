// Manifest files -> session directories: user manifests (glob(3) for patterns) and resolved
// session lists (literal, C-escaped lines).
#include "host/run/manifest.h"

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "host/io/quote.h"

namespace gazeflow {

namespace {

// Every resolved list starts with this; a file that starts with it but names another version
// is refused rather than read as a user manifest (where its lines would become globs again).
constexpr std::string_view kResolvedListPrefix = "# gazeflow resolved session list";

std::string_view trim(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string_view first_line(std::string_view text) { return text.substr(0, text.find('\n')); }

bool glob_dirs(const std::string& pattern, std::vector<std::string>* matches) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), GLOB_ONLYDIR, nullptr, &g);
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) matches->push_back(g.gl_pathv[i]);  // sorted
  globfree(&g);
  return rc == 0 || rc == GLOB_NOMATCH;
}

}  // namespace

Status parse_user_manifest(std::string_view text, const std::string& path,
                           const PatternExpander& expand, std::vector<std::string>* sessions) {
  namespace fs = std::filesystem;
  const fs::path base = fs::path(path).parent_path();
  int n = 0;
  for (size_t b = 0; b < text.size();) {
    const size_t e = std::min(text.find('\n', b), text.size());
    const std::string entry(trim(text.substr(b, e - b)));
    b = e + 1;
    ++n;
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
    std::vector<std::string> matches;
    if (!expand(full, &matches))
      return Status::Error(where + ": cannot expand " + entry + " (a read error)");
    if (matches.empty()) return Status::Error(where + ": no session directory matches " + entry);
    sessions->insert(sessions->end(), matches.begin(), matches.end());
  }
  return Status::Ok();
}

Status parse_resolved_list(std::string_view text, const std::string& path,
                           std::vector<std::string>* sessions) {
  if (first_line(text) != kResolvedListHeader)
    return Status::Error(path + ":1: not a resolved session list (the first line must be '" +
                         std::string(kResolvedListHeader) + "')");
  // Literal: every line after the header is one session, with no trimming, comment or glob.
  std::vector<std::string> out;
  int n = 1;
  for (size_t b = first_line(text).size() + 1; b < text.size();) {
    ++n;
    const std::string where = path + ":" + std::to_string(n);
    const size_t e = text.find('\n', b);
    // The writer ends every line with a newline: a last line without one was cut off.
    if (e == std::string_view::npos)
      return Status::Error(where + ": the last line has no newline (the file was cut off)");
    std::string session, why;
    if (!quote::c_unescape(text.substr(b, e - b), &session, &why))
      return Status::Error(where + ": " + why);
    if (session.empty() || session[0] != '/')
      return Status::Error(where + ": not an absolute path (a resolved session list holds "
                                   "absolute paths only)");
    if (session.find('\0') != std::string::npos)
      return Status::Error(where + ": a NUL byte in the path");
    out.push_back(std::move(session));
    b = e + 1;
  }
  sessions->insert(sessions->end(), out.begin(), out.end());
  return Status::Ok();
}

Status resolved_list(const std::vector<std::string>& sessions, std::string* text) {
  std::string t = std::string(kResolvedListHeader) + "\n";
  for (const std::string& s : sessions) {
    const bool relative = s.empty() || s[0] != '/';
    if (relative || s.find('\0') != std::string::npos) {
      std::string m = "session \"";  // built by appending: GCC 12 warns on "x" + string&&
      m += quote::c_escape(s);
      m += relative ? "\": a resolved session list holds absolute paths only"
                    : "\": a session path with a NUL byte";
      return Status::Error(m);
    }
    t += quote::c_escape(s);
    t += '\n';
  }
  *text = std::move(t);
  return Status::Ok();
}

Status read_manifest(const std::string& path, std::vector<std::string>* sessions) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::Error(path + ": read error");
  const std::string_view head = first_line(text);
  if (head.substr(0, kResolvedListPrefix.size()) == kResolvedListPrefix) {
    if (head != kResolvedListHeader)
      return Status::Error(path + ":1: a resolved session list of another version ('" +
                           quote::c_escape(head) + "'); this gazeflow reads '" +
                           std::string(kResolvedListHeader) + "'");
    return parse_resolved_list(text, path, sessions);
  }
  return parse_user_manifest(text, path, glob_dirs, sessions);
}

}  // namespace gazeflow
