// Frame numbers come from the file names (docs/formats.md "Session directory",
// docs/guarantees.md "Strict input"): a missing frame is an error that
// names it, never a silent renumbering of every later frame.
#include "host/io/session_reader.h"

#include <filesystem>
#include <initializer_list>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/geometry/rotation.h"
#include "host/io/rig_yaml.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class SessionReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gazeflow_reader_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "right");
    fs::create_directories(dir_ / "left");
    StereoRig r;
    r.image_width = 16;
    r.image_height = 12;
    r.right.K = r.left.K = cv::Matx33d(20, 0, 8, 0, 20, 6, 0, 0, 1);
    r.R = rotation_from_ypr({-15, 0, 0});
    r.T = {200, 0, 0};
    ASSERT_TRUE(save_rig((dir_ / "rig.yml").string(), r).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }

  void frames(const char* cam, std::initializer_list<int> numbers) {
    for (int n : numbers) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", n);
      ASSERT_TRUE(cv::imwrite((dir_ / cam / name).string(), cv::Mat(12, 16, CV_8UC1, cv::Scalar(n))));
    }
  }

  fs::path dir_;
};

TEST_F(SessionReaderTest, FramesAreNumberedByTheirFileNames) {
  frames("right", {5, 6, 7});
  frames("left", {5, 6, 7});
  SessionReader r;
  ASSERT_TRUE(r.open(dir_.string()).ok());
  EXPECT_EQ(r.frame_count(), 3);
  StereoFrame f;
  Status s;
  for (int expected : {5, 6, 7}) {
    ASSERT_TRUE(r.next(&f, &s)) << s.message();
    EXPECT_EQ(f.index, expected);
    EXPECT_DOUBLE_EQ(f.time_s, expected / r.rig().fps);
    EXPECT_EQ(f.right.at<uint8_t>(0, 0), expected);
  }
  EXPECT_FALSE(r.next(&f, &s));
  EXPECT_TRUE(s.ok());
}

TEST_F(SessionReaderTest, AFrameMissingInBothCamerasIsAnError) {
  frames("right", {0, 1, 2, 4});
  frames("left", {0, 1, 2, 4});
  SessionReader r;
  const Status s = r.open(dir_.string());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 3 is missing"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("000002.png is followed by 000004.png"), std::string::npos)
      << s.message();
}

TEST_F(SessionReaderTest, AFrameMissingInOneCameraIsAnError) {
  frames("right", {0, 1, 2, 3});
  frames("left", {0, 1, 3});
  SessionReader r;
  const Status s = r.open(dir_.string());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 2 is in right/ but not in left/"), std::string::npos)
      << s.message();
}

TEST_F(SessionReaderTest, AFileWithoutANumberIsAnError) {
  frames("right", {0});
  frames("left", {0});
  ASSERT_TRUE(cv::imwrite((dir_ / "right" / "cover.png").string(), cv::Mat(12, 16, CV_8UC1)));
  SessionReader r;
  const Status s = r.open(dir_.string());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cover.png: no frame number"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace gazeflow
