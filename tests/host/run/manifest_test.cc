// host/run/manifest: lines, comments, globs and relative paths of `batch --manifest`.
#include "host/run/manifest.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class Manifest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gazeflow_manifest_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    for (const char* d : {"sessions/b2", "sessions/a1", "sessions/a3", "other"})
      fs::create_directories(dir_ / d);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) {
    const fs::path p = dir_ / "list.txt";
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
};

TEST_F(Manifest, LinesCommentsGlobsAndRelativePaths) {
  const std::string path = write("# the pilot study\n\n  other  \r\nsessions/a*\n" +
                                 (dir_ / "sessions/b2").string() + "\n");
  std::vector<std::string> s;
  ASSERT_TRUE(read_manifest(path, &s).ok());
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0], (dir_ / "other").string());  // relative to the manifest, trimmed
  EXPECT_EQ(s[1], (dir_ / "sessions/a1").string());  // a pattern's matches sorted
  EXPECT_EQ(s[2], (dir_ / "sessions/a3").string());
  EXPECT_EQ(s[3], (dir_ / "sessions/b2").string());
}

TEST_F(Manifest, ErrorsNameFileAndLine) {
  std::vector<std::string> s;
  const std::string path = write("other\n# fine\nsessions/z*\n");
  const Status e = read_manifest(path, &s);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.message(), path + ":3: no session directory matches sessions/z*");
  const Status missing = read_manifest((dir_ / "nope.txt").string(), &s);
  EXPECT_EQ(missing.message(), (dir_ / "nope.txt").string() + ": cannot open");
}

}  // namespace
}  // namespace gazeflow
