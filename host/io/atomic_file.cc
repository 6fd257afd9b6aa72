// Temp-file-and-rename writer.
#include "host/io/atomic_file.h"

#include <filesystem>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <unistd.h>

namespace gazeflow {

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

Status AtomicFile::commit() {
  if (!out_.is_open()) return Status::Error(path_ + ": cannot open for writing");
  out_.flush();
  const bool good = out_.good();
  out_.close();
  if (!good) return Status::Error(path_ + ": write failed");
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    return Status::Error(path_ + ": " + std::strerror(errno));
  committed_ = true;
  return Status::Ok();
}

Status write_file_atomic(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  if (!f.is_open()) return Status::Error(path + ": cannot open for writing");
  f.stream() << contents;
  return f.commit();
}

Status replace_directory(const std::string& from, const std::string& to) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(to, ec)) fs::remove_all(to, ec);
  if (ec) return Status::Error(to + ": cannot remove the earlier output: " + ec.message());
  fs::rename(from, to, ec);
  if (ec) return Status::Error(to + ": cannot move " + from + " there: " + ec.message());
  return Status::Ok();
}

}  // namespace gazeflow
