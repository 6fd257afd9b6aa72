// image_header: the sizes OpenCV's encoders write are read back from the headers alone, for
// every format a session may hold, and a header cut short declares nothing.
#include "host/io/image_header.h"

#include <algorithm>
#include <cstring>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace gazeflow {
namespace {

std::vector<unsigned char> encoded(const std::string& ext, const cv::Mat& img,
                                   const std::vector<int>& params = {}) {
  std::vector<unsigned char> b;
  EXPECT_TRUE(cv::imencode(ext, img, b, params)) << ext;
  return b;
}

TEST(ImageHeader, SizesOfEveryFormatMatchTheEncoder) {
  const cv::Mat grey(37, 53, CV_8UC1, cv::Scalar(90)), colour(41, 29, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat deep(23, 31, CV_16UC1, cv::Scalar(4000));
  struct Case {
    std::string ext;
    cv::Mat img;
    std::vector<int> params;
  };
  const Case cases[] = {{".png", grey, {}},  {".png", deep, {}},  {".jpg", colour, {}},
                        {".bmp", colour, {}}, {".bmp", grey, {}}, {".ppm", colour, {}},
                        {".pgm", deep, {}},  {".pbm", grey, {}},  {".tif", colour, {}},
                        {".tif", deep, {}},  {".pgm", grey, {cv::IMWRITE_PXM_BINARY, 0}}};
  for (const Case& c : cases) {
    const std::vector<unsigned char> b = encoded(c.ext, c.img, c.params);
    ImageHeaderSize s;
    ASSERT_TRUE(image_header_size(b, &s)) << c.ext;
    EXPECT_EQ(s.width, static_cast<uint64_t>(c.img.cols)) << c.ext;
    EXPECT_EQ(s.height, static_cast<uint64_t>(c.img.rows)) << c.ext;
    EXPECT_LE(s.block_pixels, s.width * s.height) << c.ext;
    // Cut inside the header: no size (the TIFF's IFD sits after its strips, so cut at 7; a
    // PNM's height follows its width).
    const bool pnm = c.ext == ".ppm" || c.ext == ".pgm" || c.ext == ".pbm";
    const size_t cut = c.ext == ".tif" ? 7 : c.ext == ".jpg" ? 100 : pnm ? 5 : 10;
    const std::vector<unsigned char> short_b(b.begin(), b.begin() + std::min(cut, b.size()));
    EXPECT_FALSE(image_header_size(short_b, &s)) << c.ext;
  }
}

TEST(ImageHeader, TopDownBmpCommentedPnmAndTiledTiff) {
  std::vector<unsigned char> bmp = encoded(".bmp", cv::Mat(12, 34, CV_8UC3, cv::Scalar(0)));
  const int32_t top_down = -12;
  std::memcpy(&bmp[22], &top_down, 4);  // little-endian hosts only, as the BMP file is
  ImageHeaderSize s;
  ASSERT_TRUE(bmp_header_size(bmp, &s));
  EXPECT_EQ(s.width, 34u);
  EXPECT_EQ(s.height, 12u);

  const std::string pnm = "P5\n# made by hand\n 640\t# width\n480\n255\n";
  ASSERT_TRUE(pnm_header_size({pnm.begin(), pnm.end()}, &s));
  EXPECT_EQ(s.width, 640u);
  EXPECT_EQ(s.height, 480u);
  const std::string no_height = "P6 640 ";
  EXPECT_FALSE(pnm_header_size({no_height.begin(), no_height.end()}, &s));

  // Big-endian TIFF, one IFD: width 3000 (SHORT), length 2000 (LONG), tiles 512 x 256.
  std::vector<unsigned char> tif;
  tif.reserve(64);
  for (unsigned char c : {'M', 'M', '\0', '\x2A', '\0', '\0', '\0', '\x08', '\0', '\x04'}) tif.push_back(c);
  auto entry = [&](int tag, int type, uint32_t v) {
    const unsigned char e[12] = {static_cast<unsigned char>(tag >> 8), static_cast<unsigned char>(tag),
                                 0, static_cast<unsigned char>(type), 0, 0, 0, 1,
                                 static_cast<unsigned char>(type == 3 ? v >> 8 : v >> 24),
                                 static_cast<unsigned char>(type == 3 ? v : v >> 16),
                                 static_cast<unsigned char>(type == 3 ? 0 : v >> 8),
                                 static_cast<unsigned char>(type == 3 ? 0 : v)};
    tif.insert(tif.end(), e, e + 12);
  };
  entry(256, 3, 3000);
  entry(257, 4, 2000);
  entry(322, 3, 512);
  entry(323, 3, 256);
  ASSERT_TRUE(tiff_header_size(tif, &s));
  EXPECT_EQ(s.width, 3000u);
  EXPECT_EQ(s.height, 2000u);
  EXPECT_EQ(s.block_pixels, 512u * 256u);
  tif.resize(tif.size() - 5);  // the last entry cut
  EXPECT_FALSE(tiff_header_size(tif, &s));
}

TEST(ImageHeader, JpegWithoutAFrameHeaderDeclaresNothing) {
  const std::vector<unsigned char> soi_eoi = {0xFF, 0xD8, 0xFF, 0xD9};
  const std::vector<unsigned char> sos_first = {0xFF, 0xD8, 0xFF, 0xDA, 0, 8, 1, 1, 0, 0, 63, 0};
  const std::vector<unsigned char> bad_length = {0xFF, 0xD8, 0xFF, 0xE0, 0, 0, 0, 0};
  ImageHeaderSize s;
  EXPECT_FALSE(jpeg_header_size(soi_eoi, &s));
  EXPECT_FALSE(jpeg_header_size(sos_first, &s));
  EXPECT_FALSE(jpeg_header_size(bad_length, &s));
  EXPECT_FALSE(image_header_size({'G', 'I', 'F', '8'}, &s));
}

}  // namespace
}  // namespace gazeflow
