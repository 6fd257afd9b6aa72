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

// Moves the output directory `from` to `to` (same file system), replacing an earlier output
// directory at `to`. Only a `to` that holds nothing but gazeflow's own output files
// (output_files::kAll, and their temp files) is replaced, file by file: anything else there
// is an error and `to` stays as it was, so a command never deletes what it did not write
// (docs/guarantees.md). `to` is absent only between its removal and the rename.
Status replace_output_directory(const std::string& from, const std::string& to);

// True when every entry of `dir` is one of gazeflow's output files (or a temp file of
// one); *foreign gets the first other entry's name otherwise.
bool holds_only_output_files(const std::string& dir, std::string* foreign);

}  // namespace gazeflow
