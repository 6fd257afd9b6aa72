// read_grey_image: the grey values OpenCV's decoder gives, for every PNG flavour in the
// opencv-doc samples (grey, RGB, palette, grey + alpha, RGBA, colour-managed), and a corrupt
// PNG as one Status naming the file with nothing printed by libpng.
#include "host/io/grey_image.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

// A few dozen bytes may declare 30000 x 30000 pixels: refused from the header, before any
// decoder allocates 2.7 GB for it (found by perf/fuzz, grey_image target).
TEST(GreyImage, HeadersDeclaringHugeImagesAreRefusedBeforeDecoding) {
  const fs::path dir = fs::temp_directory_path() / ("gazeflow_huge_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto le32 = [](uint32_t v) {
    return std::string{char(v), char(v >> 8), char(v >> 16), char(v >> 24)};
  };
  const std::string bmp = "BM" + le32(54) + le32(0) + le32(54) + le32(40) + le32(30000) +
                          le32(30000) + std::string("\x01\x00\x18\x00", 4) + std::string(24, '\0');
  std::string tif = std::string("II*\0", 4) + le32(8) + std::string("\x03\x00", 2);
  for (const auto& [tag, v] : {std::pair<int, uint32_t>{256, 30000}, {257, 30000}, {277, 3}})
    tif += std::string{char(tag), char(tag >> 8), 4, 0} + le32(1) + le32(v);
  std::string png16;  // 16-bit: the path through OpenCV's decoder
  {
    std::vector<unsigned char> b;
    ASSERT_TRUE(cv::imencode(".png", cv::Mat(2, 2, CV_16UC1, cv::Scalar(1)), b));
    png16.assign(b.begin(), b.end());
    png16.replace(16, 8, std::string("\x00\x00\x75\x30\x00\x00\x75\x30", 8));
  }
  const std::pair<std::string, std::string> files[] = {
      {"huge.bmp", bmp},
      {"huge.ppm", "P6\n30000 30000\n255\n" + std::string(64, '\0')},
      {"huge.tif", tif},
      {"huge.png", png16},
      {"wide.pgm", "P5\n70000 1\n255\n" + std::string(64, '\0')},
      // Found by the fuzzer: OpenCV reads 30606 x 33655 here, the '#' ending the width.
      {"hash.ppm", std::string("P6\t30606#33655\n\r1#1")},
  };
  for (const auto& [name, content] : files) {
    const std::string path = (dir / name).string();
    std::ofstream(path, std::ios::binary) << content;
    cv::Mat grey;
    EXPECT_EQ(read_grey_image(path, &grey).message(),
              path + ": unreadable image (image larger than 65536 px a side or 2^25 pixels)")
        << name;
  }
  const std::string no_size = (dir / "nosize.jpg").string();
  std::ofstream(no_size, std::ios::binary) << std::string("\xFF\xD8\xFF\xD9", 4);
  cv::Mat grey;
  EXPECT_EQ(read_grey_image(no_size, &grey).message(),
            no_size + ": unreadable image (no image size in its header)");
  fs::remove_all(dir);
}

// Every format a session may hold still decodes to OpenCV's grey values.
TEST(GreyImage, EveryFormatDecodesAsOpenCvDoes) {
  const fs::path dir = fs::temp_directory_path() / ("gazeflow_fmt_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  cv::Mat colour(48, 64, CV_8UC3);
  cv::randu(colour, 0, 255);
  for (const std::string ext : {".jpg", ".bmp", ".ppm", ".pgm", ".tif", ".png"}) {
    const std::string path = (dir / ("frame" + ext)).string();
    cv::Mat img = colour;
    if (ext == ".pgm") cv::cvtColor(colour, img, cv::COLOR_BGR2GRAY);
    ASSERT_TRUE(cv::imwrite(path, img)) << ext;
    cv::Mat expected, grey;
    to_grey(cv::imread(path, cv::IMREAD_UNCHANGED), &expected);
    const Status s = read_grey_image(path, &grey);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(cv::norm(grey, expected, cv::NORM_INF), 0) << ext;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gazeflow
