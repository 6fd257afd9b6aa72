// Temp-file-and-rename writer.
#include "host/io/atomic_file.h"

#include "host/io/output_files.h"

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

bool holds_only_output_files(const std::string& dir, std::string* foreign) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    bool ours = false;
    std::error_code type_ec;
    if (it->is_regular_file(type_ec) && !it->is_symlink(type_ec))
      for (const char* f : output_files::kAll) {
        const std::string own(f), tmp = own + ".tmp.";
        ours = ours || name == own || name.rfind(tmp, 0) == 0;
      }
    if (!ours) {
      if (foreign) *foreign = name;
      return false;
    }
  }
  if (ec) {
    if (foreign) *foreign = "(unreadable: " + ec.message() + ")";
    return false;
  }
  return true;
}

Status replace_output_directory(const std::string& from, const std::string& to) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(to, ec);
  if (fs::exists(st)) {
    std::string foreign;
    if (!fs::is_directory(st))
      return Status::Error(to + ": not a directory gazeflow wrote; left as it is (the run is in " +
                           from + ")");
    if (!holds_only_output_files(to, &foreign))
      return Status::Error(to + " holds '" + foreign +
                           "', which gazeflow did not write: left as it is (the run is in " +
                           from + ")");
    // File by file, never recursively: only what was checked above goes.
    for (fs::directory_iterator it(to, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code rm;
      fs::remove(it->path(), rm);
      if (rm) return Status::Error(it->path().string() + ": cannot remove the earlier output: " + rm.message());
    }
    if (!ec) fs::remove(to, ec);
    if (ec) return Status::Error(to + ": cannot remove the earlier output: " + ec.message());
  }
  fs::rename(from, to, ec);
  if (ec) return Status::Error(to + ": cannot move " + from + " there: " + ec.message());
  return Status::Ok();
}

}  // namespace gazeflow
