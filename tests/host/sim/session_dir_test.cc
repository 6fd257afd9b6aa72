// The folder a simulated session is rendered into: a recorded session is never written over;
// an earlier rendering is cleared of its own files only.
#include "host/sim/session_dir.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/host/temp_tree.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class SimSessionDir : public ::testing::Test {
 protected:
  void put(const std::string& rel, const std::string& text = "x") { tree_.put(rel, text); }
  std::string at(const std::string& rel) const { return tree_.at(rel); }
  test::TempTree tree_{"gazeflow_sim_dir"};
};

TEST_F(SimSessionDir, ARecordedSessionIsLeftUntouched) {
  put("rec/rig.yml", "calibrated");
  put("rec/left/000000.png");
  put("rec/truth.csv", "mine");
  const Status s = prepare_sim_session_dir(at("rec"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("did not render"), std::string::npos) << s.message();
  std::ifstream in(at("rec/rig.yml"));
  std::string text;
  in >> text;
  EXPECT_EQ(text, "calibrated");
  EXPECT_TRUE(fs::exists(at("rec/left/000000.png")));
  EXPECT_FALSE(fs::exists(at("rec/") + kSimMarker));
}

TEST_F(SimSessionDir, NewAndEmptyFoldersGetTheMarker) {
  ASSERT_TRUE(prepare_sim_session_dir(at("new/s")).ok());
  EXPECT_TRUE(fs::exists(at("new/s/") + kSimMarker));
  fs::create_directories(at("empty"));
  ASSERT_TRUE(prepare_sim_session_dir(at("empty")).ok());
}

TEST_F(SimSessionDir, AnEarlierRenderingLosesItsFramesAndKeepsTheRest) {
  ASSERT_TRUE(prepare_sim_session_dir(at("sim")).ok());
  put("sim/rig.yml");
  put("sim/truth.csv");
  put("sim/left/000000.png");
  put("sim/left/000299.png");  // of a longer earlier rendering: must not stay behind
  put("sim/left/notes.txt");
  put("sim/mine.txt");
  ASSERT_TRUE(prepare_sim_session_dir(at("sim")).ok());
  EXPECT_FALSE(fs::exists(at("sim/rig.yml")));
  EXPECT_FALSE(fs::exists(at("sim/left/000299.png")));
  EXPECT_TRUE(fs::exists(at("sim/left/notes.txt")));
  EXPECT_TRUE(fs::exists(at("sim/mine.txt")));
}

TEST_F(SimSessionDir, AFileIsNoFolder) {
  put("file");
  EXPECT_FALSE(prepare_sim_session_dir(at("file")).ok());
}

}  // namespace
}  // namespace gazeflow
