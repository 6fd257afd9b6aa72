// A fingerprint of a session directory's inputs (rig.yml and zones.yml by content, the frame
// files and videos by name and size), stored in summary.json so that an output can be told
// apart from one made of other or changed input (docs/guarantees.md).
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

// Reads `session_dir`; an unreadable rig.yml or directory is an error naming it.
Status fingerprint_session(const std::string& session_dir, SessionFingerprint* out);

// 64-bit FNV-1a as 16 hex digits: detects changed input, not tampering. (No hashing library
// is among our dependencies and a fingerprint needs nothing stronger.)
std::string fnv1a_hex(const std::string& bytes);

}  // namespace gazeflow
