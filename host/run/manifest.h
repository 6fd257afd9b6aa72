// Session lists of `gazeflow batch --manifest FILE`, in two formats (docs/formats.md, "Session
// manifests"):
//  - a user manifest: one session directory or glob pattern per line, trimmed; blank lines and
//    lines starting with '#' are skipped;
//  - a resolved session list (what `gazeflow slurm` writes as ROOT/slurm/manifest.txt): the
//    header line kResolvedListHeader, then one absolute path per line, C-escaped
//    (quote::c_escape), read back literally: no glob, no trim, no comment. A list resolved
//    once means the same sessions in every task that reads it.
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "base/status.h"

namespace gazeflow {

inline constexpr std::string_view kResolvedListHeader = "# gazeflow resolved session list v1";

// Appends the sessions of `path` in file order. A resolved list (first line
// kResolvedListHeader) is read literally; any other file is a user manifest, whose patterns'
// matches are sorted and whose relative paths are taken from the manifest's own directory (as
// ffmpeg's concat lists do), so it means the same from any working directory. A pattern that
// matches nothing, a malformed line of a resolved list, or an unreadable file is an error
// naming FILE:LINE.
Status read_manifest(const std::string& path, std::vector<std::string>* sessions);

// The text of a resolved list of `sessions`. Each must be an absolute path without NUL.
Status resolved_list(const std::vector<std::string>& sessions, std::string* text);

// The two parsers behind read_manifest, on the file's text; `path` names it in errors (and is
// the base of relative lines of a user manifest). `expand` expands a user manifest's pattern
// into sorted matches: false when it could not be read (glob(3) in read_manifest; the fuzz
// target, perf/fuzz, passes a model instead of the file system).
using PatternExpander =
    std::function<bool(const std::string& pattern, std::vector<std::string>* matches)>;
Status parse_user_manifest(std::string_view text, const std::string& path,
                           const PatternExpander& expand, std::vector<std::string>* sessions);
Status parse_resolved_list(std::string_view text, const std::string& path,
                           std::vector<std::string>* sessions);

}  // namespace gazeflow
