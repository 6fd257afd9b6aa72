// host/run/manifest: lines, comments, globs and relative paths of a user manifest; the literal
// resolved session list that `gazeflow slurm` writes, round-tripping hostile names in memory
// and through real session folders.
#include "host/run/manifest.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "host/io/quote.h"
#include "host/run/slurm_job.h"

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

// Names that a user manifest would glob, trim or skip, and bytes that need escapes.
std::vector<std::string> hostile_names() {
  return {"odd[1]", "odd1", "star*", "q?", "  lead", "trail  ", " ", "new\nline", "back\\slash",
          "#hash", "\xff\xfe", "tab\tx", "cr\r", "caf\xc3\xa9", "x\\n", "a'b\"c",
          std::string(kResolvedListHeader)};
}

TEST_F(Manifest, ResolvedListReadsBackExactlyWhatWasWritten) {
  std::vector<std::string> given;
  for (const std::string& n : hostile_names()) given.push_back((dir_ / "sessions" / n).string());
  given.push_back(given[0]);  // a repeat stays a repeat
  std::string text;
  ASSERT_TRUE(resolved_list(given, &text).ok());
  EXPECT_EQ(text.rfind(std::string(kResolvedListHeader) + "\n", 0), 0u);
  for (char c : text) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), static_cast<long>(given.size() + 1));
  const std::string path = write(text);
  std::vector<std::string> back;
  const Status s = read_manifest(path, &back);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(back, given);
  EXPECT_FALSE(resolved_list({"relative/s1"}, &text).ok());
  EXPECT_FALSE(resolved_list({std::string("/a\0b", 4)}, &text).ok());
}

TEST_F(Manifest, ResolvedListErrorsNameFileAndLine) {
  const std::string h = std::string(kResolvedListHeader) + "\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {h + "/ok\nrelative\n", ":3: not an absolute path"},
      {h + "/ok\n\n", ":3: not an absolute path"},  // no blank lines: a literal empty path
      {h + "/crlf\r\n", ":2: a raw control character (0x0d)"},
      {h + "/bad\\q\n", ":2: an unknown escape \\q"},
      {h + "/nul\\x00\n", ":2: a NUL byte in the path"},
      {h + "/cut", ":2: the last line has no newline"},
      {"# gazeflow resolved session list v2\n/x\n", ":1: a resolved session list of another version"},
      {"# gazeflow resolved session list v1\r\n/x\n", ":1: a resolved session list of another version"},
  };
  for (const auto& [text, error] : cases) {
    const std::string path = write(text);
    std::vector<std::string> s;
    const Status st = read_manifest(path, &s);
    ASSERT_FALSE(st.ok()) << quote::c_escape(text);
    EXPECT_EQ(st.message().rfind(path + error, 0), 0u) << st.message();
    EXPECT_EQ(st.message().find('\n'), std::string::npos) << st.message();
    EXPECT_TRUE(s.empty());
  }
}

// The defect this format fixes: read as a user manifest, "odd[1]" is a pattern matching odd1.
TEST_F(Manifest, UserManifestsKeepTheirGlobs) {
  fs::create_directories(dir_ / "g" / "odd1");
  fs::create_directories(dir_ / "g" / "odd[1]");
  std::vector<std::string> s;
  ASSERT_TRUE(read_manifest(write("g/odd[1]\ng/odd1\n"), &s).ok());
  EXPECT_EQ(s, std::vector<std::string>({(dir_ / "g/odd1").string(), (dir_ / "g/odd1").string()}));
}

// Real session folders with hostile names: `gazeflow slurm`'s writer and the tasks' reader
// agree on every one.
TEST_F(Manifest, SlurmJobManifestNamesExactlyTheGivenFolders) {
  SlurmJobSpec spec;
  spec.gazeflow = "/usr/bin/gazeflow";
  spec.root = (dir_ / "root").string();
  for (const std::string& n : hostile_names()) {
    const fs::path d = dir_ / "real" / n;
    ASSERT_TRUE(fs::create_directories(d)) << quote::c_escape(n);
    spec.sessions.push_back(d.string());
  }
  std::string script;
  int tasks = 0;
  const Status w = write_slurm_job(spec, &script, &tasks);
  ASSERT_TRUE(w.ok()) << w.message();
  EXPECT_EQ(tasks, static_cast<int>(spec.sessions.size()));
  std::vector<std::string> back;
  const Status r = read_manifest(spec.root + "/slurm/manifest.txt", &back);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(back, spec.sessions);
  for (const std::string& s : back) EXPECT_TRUE(fs::is_directory(s)) << quote::c_escape(s);
}

}  // namespace
}  // namespace gazeflow
