// Whole-line append with rollback of a short write.
#include "host/io/row_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace gazeflow {

RowFile::~RowFile() {
  if (fd_ >= 0) ::close(fd_);
}

Status RowFile::open(const std::string& path, const std::string& header) {
  if (fd_ >= 0) ::close(fd_);
  path_ = path;
  size_ = 0;
  failed_ = Status::Ok();
  // O_NOFOLLOW: a link planted at an output's name never truncates the file it points to
  // (docs/guarantees.md, "Outputs never touch inputs").
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0 && errno == ELOOP)
    return Status::Error(path + ": is a symbolic link: not followed, not overwritten");
  if (fd_ < 0) return Status::Error(path + ": cannot open for writing: " + std::strerror(errno));
  return append(header);
}

Status RowFile::append(const std::string& line) {
  if (fd_ < 0) return Status::Error(path_ + ": not open");
  if (!failed_.ok()) return failed_;
  const std::string data = line + '\n';
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::pwrite(fd_, data.data() + done, data.size() - done, size_ + done);
    if (n > 0) {
      done += static_cast<size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    const int err = n < 0 ? errno : ENOSPC;
    // Cut the partial line off: the file stays a valid CSV of whole rows.
    if (::ftruncate(fd_, size_) != 0) {
      failed_ = Status::Error(path_ + ": write failed (" + std::strerror(err) +
                              ") and the partial row could not be removed: " +
                              std::strerror(errno));
      return failed_;
    }
    failed_ = Status::Error(path_ + ": write failed: " + std::strerror(err));
    return failed_;
  }
  size_ += static_cast<off_t>(data.size());
  return Status::Ok();
}

Status RowFile::close() {
  if (fd_ < 0) return failed_;
  const int rc = ::close(fd_);
  fd_ = -1;
  if (!failed_.ok()) return failed_;
  if (rc != 0) return Status::Error(path_ + ": close failed: " + std::strerror(errno));
  return Status::Ok();
}

}  // namespace gazeflow
