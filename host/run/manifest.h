// The session list of `gazeflow batch --manifest FILE`: one session directory per line, or a
// glob pattern; blank lines and lines starting with '#' are skipped.
#pragma once
#include <string>
#include <vector>

#include "base/status.h"

namespace gazeflow {

// Appends the sessions of `path` in file order, each pattern's matches sorted. Relative paths
// are taken from the manifest's own directory (as ffmpeg's concat lists do), so a manifest
// means the same from any working directory. A pattern that matches nothing, or an
// unreadable file, is an error naming FILE:LINE.
Status read_manifest(const std::string& path, std::vector<std::string>* sessions);

}  // namespace gazeflow
