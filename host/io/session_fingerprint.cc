// Session input fingerprint: XXH3-64 over every input file's name, size and content.
#include "host/io/session_fingerprint.h"

#include <xxhash.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

namespace gazeflow {
namespace fs = std::filesystem;

namespace {

// Read size of the streamed hash: large enough that a frame is a handful of reads.
constexpr size_t kReadBlock = 1 << 20;

std::string hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// An XXH3 state that frees itself.
struct Hasher {
  Hasher() : state(XXH3_createState()) { XXH3_64bits_reset(state); }
  ~Hasher() { XXH3_freeState(state); }
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;
  void add(const void* p, size_t n) { XXH3_64bits_update(state, p, n); }
  void add(const std::string& s) { add(s.data(), s.size() + 1); }  // with its NUL: a separator
  uint64_t digest() const { return XXH3_64bits_digest(state); }
  XXH3_state_t* state;
};

}  // namespace

std::string content_hash_hex(const std::string& bytes) {
  return hex(XXH3_64bits(bytes.data(), bytes.size()));
}

Status hash_file(const std::string& path, uint64_t* hash, int64_t* bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open");
  Hasher h;
  std::unique_ptr<char[]> buf(new char[kReadBlock]);
  int64_t total = 0;
  while (in.read(buf.get(), kReadBlock) || in.gcount() > 0) {
    h.add(buf.get(), static_cast<size_t>(in.gcount()));
    total += in.gcount();
  }
  if (in.bad()) return Status::Error(path + ": read error");
  *hash = h.digest();
  *bytes = total;
  return Status::Ok();
}

Status fingerprint_session(const std::string& session_dir, SessionFingerprint* out) {
  const fs::path dir(session_dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::Error(session_dir + ": not a session directory");
  // The input files by relative name: rig.yml (required), zones.yml, left/ and right/ frames,
  // left.* and right.* videos.
  std::vector<std::string> files;
  for (const char* name : {"rig.yml", "zones.yml"})
    if (std::string(name) == "rig.yml" || fs::exists(dir / name, ec)) files.push_back(name);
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
        if (f->is_regular_file(file_ec)) files.push_back(name + "/" + f->path().filename().string());
      }
      if (sub_ec) return Status::Error(e.path().string() + ": " + sub_ec.message());
    } else if (e.is_regular_file(type_ec) && (stem == "left" || stem == "right")) {
      files.push_back(name);
    }
  }
  if (ec) return Status::Error(session_dir + ": " + ec.message());
  std::sort(files.begin(), files.end());
  SessionFingerprint fp;
  Hasher all;
  for (const std::string& rel : files) {
    uint64_t h = 0;
    int64_t size = 0;
    if (Status s = hash_file((dir / rel).string(), &h, &size); !s.ok()) return s;
    if (rel == "rig.yml") fp.rig_hash = hex(h);
    // Name, size and content hash of each file, in name order.
    all.add(rel);
    all.add(std::to_string(size));
    all.add(&h, sizeof h);
    ++fp.files;
    fp.bytes += size;
  }
  fp.hash = hex(all.digest());
  *out = std::move(fp);
  return Status::Ok();
}

}  // namespace gazeflow
