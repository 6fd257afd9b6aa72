// A folder of its own under /tmp for one test (named by a prefix and the process id), removed
// when the test ends, with helpers to write files into it by relative path.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace gazeflow::test {

class TempTree {
 public:
  explicit TempTree(const std::string& prefix)
      : root_(std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  ~TempTree() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  TempTree(const TempTree&) = delete;
  TempTree& operator=(const TempTree&) = delete;

  const std::filesystem::path& root() const { return root_; }
  std::string at(const std::string& rel) const { return (root_ / rel).string(); }
  // Writes `text` to root/rel (binary, truncated), creating the folders above it.
  void put(const std::string& rel, const std::string& text = "x") const {
    std::filesystem::create_directories((root_ / rel).parent_path());
    std::ofstream(root_ / rel, std::ios::binary | std::ios::trunc) << text;
  }

 private:
  std::filesystem::path root_;
};

}  // namespace gazeflow::test
