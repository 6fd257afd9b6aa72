// Session input fingerprint: content hashes of the small files, name + size of the frames.
#include "host/io/session_fingerprint.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace gazeflow {
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kFnvOffset = 1469598103934665603ull, kFnvPrime = 1099511628211ull;

uint64_t fnv1a(uint64_t h, const std::string& bytes) {
  for (unsigned char c : bytes) h = (h ^ c) * kFnvPrime;
  return h;
}

std::string hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Status read_bytes(const fs::path& p, std::string* out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return Status::Error(p.string() + ": cannot open");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Status::Error(p.string() + ": read error");
  *out = ss.str();
  return Status::Ok();
}

}  // namespace

std::string fnv1a_hex(const std::string& bytes) { return hex(fnv1a(kFnvOffset, bytes)); }

Status fingerprint_session(const std::string& session_dir, SessionFingerprint* out) {
  const fs::path dir(session_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(session_dir + ": not a session directory");
  SessionFingerprint fp;
  uint64_t h = kFnvOffset;
  // Small files by content: their names are fixed, so the content is all that changes.
  for (const char* name : {"rig.yml", "zones.yml"}) {
    const fs::path p = dir / name;
    if (!fs::exists(p, ec) && std::string(name) != "rig.yml") continue;
    std::string bytes;
    if (Status s = read_bytes(p, &bytes); !s.ok()) return s;
    if (std::string(name) == "rig.yml") fp.rig_hash = fnv1a_hex(bytes);
    h = fnv1a(h, std::string(name) + '\0' + bytes + '\0');
    ++fp.files;
    fp.bytes += static_cast<int64_t>(bytes.size());
  }
  // Frames and videos by relative name and size: hashing gigabytes of frames would cost
  // more than the run, and a changed frame file all but always changes its size.
  std::vector<std::pair<std::string, uintmax_t>> entries;
  auto add = [&](const fs::directory_entry& e, const std::string& rel) -> Status {
    std::error_code size_ec;
    const uintmax_t size = e.file_size(size_ec);
    if (size_ec) return Status::Error(e.path().string() + ": " + size_ec.message());
    entries.emplace_back(rel, size);
    return Status::Ok();
  };
  // Non-throwing iteration: a looping symlink is skipped as it is by the reader.
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& e = *it;
    const std::string name = e.path().filename().string();
    const std::string stem = e.path().stem().string();
    std::error_code type_ec;
    if (e.is_directory(type_ec) && (name == "left" || name == "right")) {
      std::error_code sub_ec;
      for (fs::directory_iterator f(e.path(), sub_ec); !sub_ec && f != end; f.increment(sub_ec)) {
        std::error_code file_ec;
        if (f->is_regular_file(file_ec))
          if (Status s = add(*f, name + "/" + f->path().filename().string()); !s.ok()) return s;
      }
      if (sub_ec) return Status::Error(e.path().string() + ": " + sub_ec.message());
    } else if (e.is_regular_file(type_ec) && (stem == "left" || stem == "right")) {
      if (Status s = add(e, name); !s.ok()) return s;
    }
  }
  std::sort(entries.begin(), entries.end());
  for (const auto& [rel, size] : entries) {
    h = fnv1a(h, rel + '\0' + std::to_string(size) + '\0');
    ++fp.files;
    fp.bytes += static_cast<int64_t>(size);
  }
  fp.hash = hex(h);
  *out = std::move(fp);
  return Status::Ok();
}

}  // namespace gazeflow
