// The folder a simulated session is rendered into: a recorded session is never written over;
// an earlier rendering is cleared of its own files only.
#include "host/sim/session_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class SimSessionDir : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("gazeflow_sim_dir_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  void put(const std::string& rel, const std::string& text = "x") {
    fs::create_directories((root_ / rel).parent_path());
    std::ofstream(root_ / rel) << text;
  }
  std::string at(const std::string& rel) const { return (root_ / rel).string(); }
  fs::path root_;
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
