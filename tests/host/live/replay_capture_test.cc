// Real-time replay of a recorded session: forwards then backwards for `repeat` passes, frames
// numbered by capture time, an injected stall leaves its frame numbers out, stop() ends it.
#include "host/live/replay_capture.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>

#include <opencv2/imgcodecs.hpp>

#include "engine/geometry/rotation.h"
#include "host/io/rig_yaml.h"

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

class ReplayCaptureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gazeflow_replay_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "right");
    fs::create_directories(dir_ / "left");
    StereoRig r;
    r.image_width = 16;
    r.image_height = 12;
    r.fps = 50;
    r.right.K = r.left.K = cv::Matx33d(20, 0, 8, 0, 20, 6, 0, 0, 1);
    r.R = rotation_from_ypr({-15, 0, 0});
    r.T = {200, 0, 0};
    ASSERT_TRUE(save_rig((dir_ / "rig.yml").string(), r).ok());
    for (int n = 0; n < 5; ++n) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", n);
      for (const char* cam : {"right", "left"})
        ASSERT_TRUE(cv::imwrite((dir_ / cam / name).string(), cv::Mat(12, 16, CV_8UC1, cv::Scalar(10 * n))));
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  struct Played {
    std::vector<int> index, shown;  // frame numbers, and which recorded frame each showed
    int ends = 0;
    Status end;
  };
  // Plays `spec` until it ends by itself or for `max_s`, then stops it.
  Played play(RigSpec spec, double max_s) {
    spec.session_dir = dir_.string();
    ReplayCapture c(spec);
    Played p;
    EXPECT_TRUE(c.open().ok());
    EXPECT_EQ(c.rig().fps, 50);
    std::mutex m;
    c.start(
        [&](StereoFrame&& f, LiveClock::time_point) {
          std::lock_guard<std::mutex> lock(m);
          p.index.push_back(f.index);
          p.shown.push_back(f.right.at<uint8_t>(0, 0) / 10);
          EXPECT_DOUBLE_EQ(f.time_s, f.index / 50.0);
        },
        [&](const Status& s) {
          std::lock_guard<std::mutex> lock(m);
          ++p.ends;
          p.end = s;
        });
    const auto until = LiveClock::now() + std::chrono::duration<double>(max_s);
    while (LiveClock::now() < until) {
      {
        std::lock_guard<std::mutex> lock(m);
        if (p.ends) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    c.stop();
    return p;
  }

  fs::path dir_;
};

TEST_F(ReplayCaptureTest, PlaysForwardsThenBackwardsForItsPasses) {
  RigSpec spec;
  spec.kind = RigSpec::Kind::kReplay;
  spec.repeat = 3;
  const Played p = play(spec, 5);
  EXPECT_EQ(p.ends, 1);
  EXPECT_TRUE(p.end.ok());
  // 5 + 4 + 4 frames; a late tick may skip a number, never repeat or reorder one.
  ASSERT_FALSE(p.index.empty());
  EXPECT_GE(p.index.size(), 11u);
  for (size_t i = 1; i < p.index.size(); ++i) EXPECT_LT(p.index[i - 1], p.index[i]);
  const std::vector<int> order{0, 1, 2, 3, 4, 3, 2, 1, 0, 1, 2, 3, 4};
  for (size_t i = 0; i < p.index.size(); ++i) {
    ASSERT_LT(p.index[i], 13);
    EXPECT_EQ(p.shown[i], order[p.index[i]]) << "frame " << p.index[i];
  }
}

TEST_F(ReplayCaptureTest, AStallLeavesItsFrameNumbersOutAndStopEndsTheStream) {
  RigSpec spec;
  spec.kind = RigSpec::Kind::kReplay;
  spec.stall_at_s = 0.1;   // frames 5..14 at 50 fps
  spec.stall_for_s = 0.2;
  const Played p = play(spec, 0.6);
  EXPECT_EQ(p.ends, 1);  // by stop()
  ASSERT_FALSE(p.index.empty());
  for (int i : p.index) EXPECT_TRUE(i < 5 || i >= 15) << "frame " << i << " during the stall";
  EXPECT_GT(p.index.back(), 15) << "the stream did not resume";
}

}  // namespace
}  // namespace gazeflow
