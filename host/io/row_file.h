// An append-only text file written one whole line at a time (poses.csv, events.csv): each
// line goes to the kernel in pwrite(2) calls at once, so a kill -9 keeps every line written,
// and a short write (disk full, file-size limit) is cut back to the last complete line.
#pragma once
#include <sys/types.h>

#include <string>

#include "base/status.h"

namespace gazeflow {

class RowFile {
 public:
  RowFile() = default;
  ~RowFile();
  RowFile(const RowFile&) = delete;
  RowFile& operator=(const RowFile&) = delete;

  // Creates or truncates `path` and writes `header` as its first line.
  Status open(const std::string& path, const std::string& header);
  // Appends `line` and a newline, or nothing: after an error the file ends at the last
  // complete line and every later append returns the same error (naming the file).
  Status append(const std::string& line);
  Status close();

  const std::string& path() const { return path_; }
  bool is_open() const { return fd_ >= 0; }

 private:
  std::string path_;
  int fd_ = -1;
  off_t size_ = 0;  // bytes of complete lines
  Status failed_;
};

}  // namespace gazeflow
