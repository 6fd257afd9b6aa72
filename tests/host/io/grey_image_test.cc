// read_grey_image: the grey values OpenCV's decoder gives, for every PNG flavour in the
// opencv-doc samples (grey, RGB, palette, grey + alpha, RGBA, colour-managed), and a corrupt
// PNG as one Status naming the file with nothing printed by libpng.
#include "host/io/grey_image.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace gazeflow {
namespace {
namespace fs = std::filesystem;

TEST(GreyImage, SameGreyAsOpenCvForEverySamplePng) {
  int checked = 0;
  for (const auto& e : fs::directory_iterator(GAZEFLOW_OPENCV_SAMPLES)) {
    if (e.path().extension() != ".png") continue;
    const cv::Mat decoded = cv::imread(e.path().string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(decoded.empty()) << e.path();
    cv::Mat expected, grey;
    to_grey(decoded, &expected);
    const Status s = read_grey_image(e.path().string(), &grey);
    ASSERT_TRUE(s.ok()) << s.message();
    ASSERT_EQ(grey.type(), CV_8UC1) << e.path();
    ASSERT_EQ(grey.size(), expected.size()) << e.path();
    EXPECT_EQ(cv::norm(grey, expected, cv::NORM_INF), 0) << e.path();
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(GreyImage, CorruptPngIsOneStatusAndNoLibpngOutput) {
  const fs::path dir = fs::temp_directory_path() / ("gazeflow_grey_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(std::string(GAZEFLOW_OPENCV_SAMPLES) + "/box.png", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 2000u);
  const std::pair<std::string, std::string> files[] = {
      {"truncated.png", bytes.substr(0, bytes.size() / 2)},
      {"garbage.png", bytes.substr(0, 8) + std::string(200, 'x')},
      {"empty.png", ""},
      {"text.png", "not an image at all"},
  };
  for (const auto& [name, content] : files) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << content;
    cv::Mat grey;
    ::testing::internal::CaptureStderr();
    const Status s = read_grey_image(path, &grey);
    const std::string printed = ::testing::internal::GetCapturedStderr();
    EXPECT_FALSE(s.ok()) << name;
    EXPECT_EQ(s.message().rfind(path + ": unreadable image", 0), 0u) << s.message();
    EXPECT_EQ(printed, "") << name;
  }
  cv::Mat grey;
  EXPECT_EQ(read_grey_image((dir / "absent.png").string(), &grey).message(),
            (dir / "absent.png").string() + ": cannot open");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gazeflow
