// Writes a whole file or nothing: data goes to PATH.tmp.<pid>, renamed onto PATH on commit,
// so a crash or an error never leaves a half-written output behind.
#pragma once
#include <fstream>
#include <string>

#include "base/status.h"

namespace gazeflow {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();  // removes the temp file if commit() was not reached
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  bool is_open() const { return out_.is_open(); }
  const std::string& temp_path() const { return tmp_; }
  std::ofstream& stream() { return out_; }
  Status commit();

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Convenience: writes `contents` to `path` atomically.
Status write_file_atomic(const std::string& path, const std::string& contents);

// Moves directory `from` to `to` (same file system), replacing `to` and whatever it holds.
// `to` is absent only between the removal and the rename.
Status replace_directory(const std::string& from, const std::string& to);

}  // namespace gazeflow
