// host/run/batch_json: the writer's entries read back, and a hand-edited ROOT/batch.json whose
// numbers are out of range refused with the file, the session, the key and the value.
#include "host/run/batch_json.h"

#include <gtest/gtest.h>

#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/host/temp_tree.h"

namespace gazeflow {
namespace {

namespace fs = std::filesystem;

class BatchJson : public ::testing::Test {
 protected:
  // ROOT/batch.json with one session entry of these members.
  std::string write(const std::string& members) {
    const fs::path p = dir_ / "batch.json";
    std::ofstream(p) << R"({"sessions": [{"name": "s1", "session": "study/s1", "status": "done", )"
                     << members << "}]}\n";
    return p.string();
  }
  test::TempTree tree_{"gazeflow_batch_json"};
  const fs::path& dir_ = tree_.root();
};

TEST_F(BatchJson, EntriesReadBackAsWritten) {
  BatchEntry done;
  done.name = "s1";
  done.session = "study/s1";
  done.status = "done";
  done.output = "out/s1";
  done.has_summary = true;
  done.frames = INT_MAX;  // the limits are in range
  done.frames_with_pose = 0;
  done.init_frame = -1;
  done.wall_s = 2.5;
  done.fps = std::nan("");  // written as null
  BatchEntry failed;
  failed.name = "s2";
  failed.status = "failed";
  failed.exit_code = 1;
  failed.error = "study/s2/left/000007.png: cannot read";
  const std::string path = (dir_ / "batch.json").string();
  ASSERT_TRUE(write_batch_json(path, {done, failed}).ok());
  std::vector<BatchEntry> back;
  const Status s = read_batch_json(path, &back);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[0].has_summary);
  EXPECT_EQ(back[0].frames, INT_MAX);
  EXPECT_EQ(back[0].init_frame, -1);
  EXPECT_EQ(back[0].wall_s, 2.5);
  EXPECT_TRUE(std::isnan(back[0].fps));
  EXPECT_FALSE(back[1].has_summary);
  EXPECT_EQ(back[1].exit_code, 1);
  EXPECT_EQ(back[1].error, failed.error);
}

// `frames: 1e300` typed into batch.json once showed as -2147483648 in the batch report.
TEST_F(BatchJson, NumbersOutOfRangeAreErrorsNamingFileSessionKeyAndValue) {
  const std::string base = R"("exit_code": 0, "output": "out/s1", )";
  auto refused = [&](const std::string& members, const std::string& expected) {
    const std::string path = write(members);
    std::vector<BatchEntry> entries;
    const Status s = read_batch_json(path, &entries);
    ASSERT_FALSE(s.ok()) << members;
    EXPECT_EQ(s.message(), path + ": session 's1': " + expected);
  };
  refused(base + R"("frames": 1e300)", "'frames' is 1e+300, not a frame count");
  refused(base + R"("frames": -1)", "'frames' is -1, not a frame count");
  refused(base + R"("frames": 2147483648)", "'frames' is 2147483648, not a frame count");
  refused(base + R"("frames": 16, "frames_with_pose": 1.5)",
          "'frames_with_pose' is 1.5, not a frame count");
  refused(base + R"("frames": 16, "init_frame": -2147483649)",
          "'init_frame' is -2147483649, not a frame number or -1");
  refused(base + R"("frames": 16, "wall_s": -2.1)", "'wall_s' is -2.1, not a time in seconds");
  refused(base + R"("frames": 16, "fps": "7.6")", "'fps' is a string, not a rate");
  refused(R"("exit_code": 1e300)", "'exit_code' is 1e+300, not an exit code");
  refused(R"("exit_code": -1)", "'exit_code' is -1, not an exit code");
}

// A folder name that is not UTF-8 survives batch.json (JSON strings are Unicode).
TEST(BatchJsonNames, ANameThatIsNotUtf8ReadsBackExactly) {
  const std::string path = ::testing::TempDir() + "/batch_json_bytes.json";
  BatchEntry e;
  e.name = "s\xff\xfe";
  e.session = "in/s";
  e.status = "done";
  ASSERT_TRUE(write_batch_json(path, {e}).ok());
  std::vector<BatchEntry> back;
  const Status s = read_batch_json(path, &back);
  ASSERT_TRUE(s.ok()) << s.message();
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].name, e.name);
}

}  // namespace
}  // namespace gazeflow
