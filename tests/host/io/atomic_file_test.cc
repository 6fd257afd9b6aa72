// replace_output_directory: an earlier output is replaced file by file; a folder holding
// anything gazeflow did not write is left as it is.
#include "host/io/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/host/temp_tree.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class ReplaceOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    put("new/poses.csv", "new");
    put("new/summary.json", "{}");
  }
  void put(const std::string& rel, const std::string& text) { tree_.put(rel, text); }
  std::string at(const std::string& rel) const { return tree_.at(rel); }
  test::TempTree tree_{"gazeflow_replace"};
  const fs::path& root_ = tree_.root();
};

TEST_F(ReplaceOutput, AnEarlierOutputIsReplaced) {
  put("old/poses.csv", "old");
  put("old/eval.json", "{}");
  put("old/report.html", "<html>");
  put("old/summary.json.tmp.123", "");
  ASSERT_TRUE(replace_output_directory(at("new"), at("old")).ok());
  EXPECT_FALSE(fs::exists(at("new")));
  EXPECT_TRUE(fs::exists(at("old/summary.json")));
  EXPECT_FALSE(fs::exists(at("old/eval.json")));
}

TEST_F(ReplaceOutput, ASessionIsNeverReplaced) {
  // The folder a batch would have moved its run onto is a recorded session.
  put("s1/rig.yml", "rig");
  put("s1/left/000000.png", "frame");
  put("s1/poses.csv", "x");
  const Status s = replace_output_directory(at("new"), at("s1"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("gazeflow did not write"), std::string::npos) << s.message();
  EXPECT_TRUE(fs::exists(at("s1/rig.yml")));
  EXPECT_TRUE(fs::exists(at("s1/left/000000.png")));
  EXPECT_TRUE(fs::exists(at("s1/poses.csv")));
  EXPECT_TRUE(fs::exists(at("new/poses.csv")));  // the run stays where it was
}

TEST_F(ReplaceOutput, AFileOrALinkIsNeverReplaced) {
  put("file", "user data");
  EXPECT_FALSE(replace_output_directory(at("new"), at("file")).ok());
  EXPECT_TRUE(fs::exists(at("file")));
  put("target/poses.csv", "x");
  fs::create_directory_symlink(root_ / "target", root_ / "link");
  EXPECT_FALSE(replace_output_directory(at("new"), at("link")).ok());
  EXPECT_TRUE(fs::exists(at("target/poses.csv")));
}

TEST_F(ReplaceOutput, HoldsOnlyOutputFiles) {
  put("o/poses.csv", "");
  put("o/.gazeflow-run", "");
  std::string foreign;
  EXPECT_TRUE(holds_only_output_files(at("o"), &foreign));
  put("o/notes.txt", "");
  EXPECT_FALSE(holds_only_output_files(at("o"), &foreign));
  EXPECT_EQ(foreign, "notes.txt");
}

}  // namespace
}  // namespace gazeflow
