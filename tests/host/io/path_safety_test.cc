// Output/input overlap: equal, inside, containing, through links; siblings that share a prefix.
#include "host/io/path_safety.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/host/temp_tree.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class PathSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(root_ / "pr" / "s1");
    fs::create_directories(root_ / "pr" / "s10");
  }
  std::string at(const std::string& rel) const { return tree_.at(rel); }
  test::TempTree tree_{"gazeflow_path_safety"};
  const fs::path& root_ = tree_.root();
};

TEST_F(PathSafety, TheFolderHoldingASessionIsRefused) {
  const Status s = check_output_apart(at("pr"), "-o", at("pr/s1"), "the session");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("contains"), std::string::npos) << s.message();
}

TEST_F(PathSafety, TheSessionItselfAndFoldersInsideItAreRefused) {
  EXPECT_FALSE(check_output_apart(at("pr/s1"), "-o", at("pr/s1"), "the session").ok());
  EXPECT_FALSE(check_output_apart(at("pr/s1/"), "-o", at("pr/s1"), "the session").ok());
  EXPECT_FALSE(check_output_apart(at("pr/s1/out"), "-o", at("pr/s1"), "the session").ok());
  EXPECT_FALSE(check_output_apart(at("pr/s10/../s1/out/x"), "-o", at("pr/s1"), "s").ok());
}

TEST_F(PathSafety, SiblingsAndNamesSharingAPrefixAreFine) {
  EXPECT_TRUE(check_output_apart(at("pr/s10"), "-o", at("pr/s1"), "the session").ok());
  EXPECT_TRUE(check_output_apart(at("pr/s1x"), "-o", at("pr/s1"), "the session").ok());
  EXPECT_TRUE(check_output_apart(at("out"), "-o", {at("pr/s1"), at("pr/s10")}, "s").ok());
}

TEST_F(PathSafety, LinksAndRelativePathsAreResolved) {
  fs::create_directory_symlink(root_ / "pr", root_ / "link");
  EXPECT_FALSE(check_output_apart(at("link"), "-o", at("pr/s1"), "the session").ok());
  EXPECT_FALSE(check_output_apart(at("link/s1/o"), "-o", at("pr/s1"), "the session").ok());
  const fs::path cwd = fs::current_path();
  fs::current_path(root_ / "pr");
  const bool refused = !check_output_apart(".", "-o", "s1", "the session").ok();
  const bool apart = check_output_apart("../out", "-o", "s1", "the session").ok();
  fs::current_path(cwd);
  EXPECT_TRUE(refused);
  EXPECT_TRUE(apart);
}

TEST_F(PathSafety, PathWithin) {
  EXPECT_TRUE(path_within(at("pr/s1/a"), at("pr")));
  EXPECT_TRUE(path_within(at("pr"), at("pr")));
  EXPECT_FALSE(path_within(at("pr"), at("pr/s1")));
  EXPECT_FALSE(path_within(at("prx"), at("pr")));
}

}  // namespace
}  // namespace gazeflow
