// A fingerprint of a session directory's inputs (rig.yml, zones.yml, the frame files and
// videos), every file by name, size and content, stored in summary.json so that an output can
// be told apart from one made of other or changed input, even a frame changed at the same
// byte size (docs/guarantees.md).
#pragma once
#include <cstdint>
#include <string>

#include "base/status.h"

namespace gazeflow {

struct SessionFingerprint {
  std::string hash;      // 16 hex digits over everything below
  std::string rig_hash;  // 16 hex digits over rig.yml's bytes
  int files = 0;         // input files counted (rig.yml, zones.yml, frames or videos)
  int64_t bytes = 0;     // their total size
};

// Reads `session_dir` and every input file in it; an unreadable rig.yml, frame, video or
// directory is an error naming it.
Status fingerprint_session(const std::string& session_dir, SessionFingerprint* out);

// XXH3-64 of `bytes` as 16 hex digits: detects changed input, not tampering (libxxhash: fast
// enough to read every frame of a session, docs/guarantees.md has its measured cost).
std::string content_hash_hex(const std::string& bytes);

// XXH3-64 of a file's bytes, streamed; the error names the file.
Status hash_file(const std::string& path, uint64_t* hash, int64_t* bytes);

}  // namespace gazeflow
