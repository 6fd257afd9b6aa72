// Grey image reading: libpng (simplified API) for plain 8-bit PNG, OpenCV for the rest.
#include "host/io/grey_image.h"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <exception>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host/io/image_header.h"

namespace gazeflow {
namespace {

uint32_t be32(const unsigned char* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}

// No camera frame comes near these (8K UHD is 33.2 Mpx, 2^25 is 33.6); past them a header is
// taken for broken. 2^25 pixels of four 64-bit channels (TIFF) are 1 GB, the most a decoder
// then allocates for the image.
constexpr uint64_t kMaxSide = 65536;
constexpr uint64_t kMaxPixels = uint64_t(1) << 25;
constexpr const char* kTooLarge = "image larger than 65536 px a side or 2^25 pixels";

bool too_large(uint64_t width, uint64_t height) {
  return width > kMaxSide || height > kMaxSide || width * height > kMaxPixels;
}

enum class PngKind { kNotPng, kPlain, kColourManaged };

// libpng's simplified reader converts 16-bit data and colour-managed files (gAMA, iCCP,
// sRGB, cHRM) to sRGB, which OpenCV does not: those few valid files keep OpenCV's decoder
// so that every PNG gives the grey values it always gave. Anything malformed is kPlain:
// libpng then says what is wrong.
PngKind png_kind(const std::vector<unsigned char>& b) {
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 8 || std::memcmp(b.data(), kSig, 8) != 0) return PngKind::kNotPng;
  if (b.size() < 8 + 8 + 13 || std::memcmp(&b[12], "IHDR", 4) != 0 || be32(&b[8]) != 13)
    return PngKind::kPlain;
  if (b[8 + 8 + 8] > 8) return PngKind::kColourManaged;  // IHDR bit depth 16
  for (size_t at = 8; at + 8 <= b.size();) {
    const uint32_t len = be32(&b[at]);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (type == "gAMA" || type == "iCCP" || type == "sRGB" || type == "cHRM")
      return PngKind::kColourManaged;
    if (type == "IDAT" || type == "IEND" || len > b.size()) break;
    at += 12 + static_cast<size_t>(len);
  }
  return PngKind::kPlain;
}

Status decode_png(const std::string& path, const std::vector<unsigned char>& bytes, cv::Mat* out) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  auto fail = [&](const char* what) {
    const std::string msg = image.message[0] ? image.message : what;
    png_image_free(&image);
    return Status::Error(path + ": unreadable image (" + msg + ")");
  };
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
    return fail("not a PNG file");
  // The header's size before allocating it: a 1-kB file may claim 10^12 pixels.
  if (too_large(image.width, image.height)) return fail(kTooLarge);
  // The file's own channels, colour in OpenCV's BGR order: no compositing, no conversion.
  uint32_t format = image.format & (PNG_FORMAT_FLAG_ALPHA | PNG_FORMAT_FLAG_COLOR);
  if (format & PNG_FORMAT_FLAG_COLOR) format |= PNG_FORMAT_FLAG_BGR;
  image.format = format;
  const int channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(format));
  cv::Mat decoded(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC(channels));
  if (!png_image_finish_read(&image, nullptr, decoded.data, static_cast<png_int_32>(decoded.step),
                             nullptr))
    return fail("decoding failed");
  png_image_free(&image);
  if (channels == 2) cv::extractChannel(decoded, decoded, 0);  // grey + alpha
  to_grey(decoded, out);
  return Status::Ok();
}

// The formats a session folder may hold (list_images' extensions), by the signatures with
// which cv::imdecode picks their decoders. OpenCV also decodes DICOM (GDCM), GDAL rasters,
// OpenEXR, ...: a 160-byte DICOM makes GDCM allocate and clear gigabytes, another trips an
// assert() in GDCM that aborts (perf/fuzz/regressions/grey_image/). A file that is not one of
// these, or that GDCM would claim ("DICM" at byte 128), is refused rather than decoded.
bool known_image_format(const std::vector<unsigned char>& b) {
  auto starts = [&](std::initializer_list<unsigned char> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  if (b.size() >= 132 && std::memcmp(&b[128], "DICM", 4) == 0) return false;
  const bool pnm = b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' &&
                   std::isspace(b[2]);
  return pnm || starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'}) ||
         starts({0xFF, 0xD8, 0xFF}) || starts({'B', 'M'}) || starts({'I', 'I', 0x2A, 0x00}) ||
         starts({'M', 'M', 0x00, 0x2A});
}

}  // namespace

void to_grey(const cv::Mat& in, cv::Mat* out) {
  if (in.channels() == 3) cv::cvtColor(in, *out, cv::COLOR_BGR2GRAY);
  else if (in.channels() == 4) cv::cvtColor(in, *out, cv::COLOR_BGRA2GRAY);
  else if (in.channels() == 2) cv::extractChannel(in, *out, 0);
  else *out = in;
  if (out->depth() != CV_8U) out->convertTo(*out, CV_8U, out->depth() == CV_16U ? 1.0 / 256 : 1.0);
}

Status read_grey_image(const std::string& path, cv::Mat* grey) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::Error(path + ": read error");
  if (bytes.empty()) return Status::Error(path + ": unreadable image (empty file)");
  if (!known_image_format(bytes))
    return Status::Error(path + ": unreadable image (not a PNG, JPEG, PNM, BMP or TIFF file)");
  const PngKind png = png_kind(bytes);
  if (png != PngKind::kPlain) {  // libpng's reader checks the size itself (decode_png)
    // The size the header declares, before OpenCV allocates it (image_header.h).
    ImageHeaderSize size;
    if (!image_header_size(bytes, &size))
      return Status::Error(path + ": unreadable image (no image size in its header)");
    if (too_large(size.width, size.height) || size.block_pixels > kMaxPixels)
      return Status::Error(path + ": unreadable image (" + kTooLarge + ")");
  }
  cv::Mat img;
  try {
    if (png == PngKind::kPlain) return decode_png(path, bytes, grey);
    img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const std::exception&) {  // cv::Exception, also for an allocation that fails
    img.release();
  }
  if (img.empty()) return Status::Error(path + ": unreadable image");
  to_grey(img, grey);
  return Status::Ok();
}

}  // namespace gazeflow
