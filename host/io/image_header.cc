// Header-only size readers for the image formats a session may hold (PNG IHDR, ITU T.81 B.2, the BMP
// info headers, Netpbm, TIFF 6.0 §2 and §15).
#include "host/io/image_header.h"

#include <algorithm>
#include <cctype>

namespace gazeflow {
namespace {

uint32_t be16(const unsigned char* p) { return uint32_t(p[0]) << 8 | p[1]; }
uint32_t le16(const unsigned char* p) { return uint32_t(p[1]) << 8 | p[0]; }
uint32_t le32(const unsigned char* p) { return le16(p) | le16(p + 2) << 16; }
uint32_t be32(const unsigned char* p) { return be16(p) << 16 | be16(p + 2); }

}  // namespace

bool png_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out) {
  static const unsigned char kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 24 || !std::equal(kSig, kSig + 8, b.begin())) return false;
  if (!std::equal(b.begin() + 12, b.begin() + 16, "IHDR")) return false;
  out->width = be32(&b[16]);
  out->height = be32(&b[20]);
  out->block_pixels = 0;
  return true;
}

bool jpeg_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out) {
  if (b.size() < 4 || b[0] != 0xFF || b[1] != 0xD8) return false;
  size_t at = 2;
  while (at + 4 <= b.size()) {
    if (b[at] != 0xFF) return false;
    const unsigned char m = b[at + 1];
    if (m == 0xFF) { ++at; continue; }                   // fill byte
    if (m == 0x01 || (m >= 0xD0 && m <= 0xD7)) { at += 2; continue; }  // no length
    if (m == 0xD9 || m == 0xDA) return false;            // EOI / SOS before any frame header
    const size_t len = be16(&b[at + 2]);
    if (len < 2) return false;
    // SOF0-SOF15 except DHT (C4), JPG (C8) and DAC (CC): P, Y, X (B.2.2).
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      if (len < 8 || at + 9 > b.size()) return false;
      out->height = be16(&b[at + 5]);
      out->width = be16(&b[at + 7]);
      out->block_pixels = 0;
      return true;
    }
    at += 2 + len;
  }
  return false;
}

bool bmp_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out) {
  if (b.size() < 26 || b[0] != 'B' || b[1] != 'M') return false;
  const uint32_t header = le32(&b[14]);
  if (header == 12) {  // BITMAPCOREHEADER: 16-bit sizes
    out->width = le16(&b[18]);
    out->height = le16(&b[20]);
  } else {
    const int32_t w = static_cast<int32_t>(le32(&b[18])), h = static_cast<int32_t>(le32(&b[22]));
    // Negative height: stored top-down.
    out->width = w < 0 ? 0 : static_cast<uint64_t>(w);
    out->height = h < 0 ? uint64_t(-int64_t(h)) : static_cast<uint64_t>(h);
  }
  out->block_pixels = 0;
  return true;
}

bool pnm_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out) {
  if (b.size() < 3 || b[0] != 'P' || b[1] < '1' || b[1] > '6') return false;
  size_t at = 2;
  uint64_t v[2];
  for (uint64_t& x : v) {
    while (at < b.size() && (std::isspace(b[at]) || b[at] == '#')) {
      if (b[at] == '#')
        while (at < b.size() && b[at] != '\n' && b[at] != '\r') ++at;
      else
        ++at;
    }
    if (at >= b.size() || !std::isdigit(b[at])) return false;
    x = 0;
    for (; at < b.size() && std::isdigit(b[at]); ++at) x = std::min<uint64_t>(x * 10 + (b[at] - '0'), uint64_t(1) << 40);
    // OpenCV's reader consumes the byte that ends a number, whatever it is: a '#' right
    // after the width starts no comment there, and the height follows it ("30606#33655").
    ++at;
  }
  out->width = v[0];
  out->height = v[1];
  out->block_pixels = 0;
  return true;
}

bool tiff_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out) {
  if (b.size() < 8) return false;
  const bool le = b[0] == 'I' && b[1] == 'I' && b[2] == 0x2A && b[3] == 0;
  const bool be = b[0] == 'M' && b[1] == 'M' && b[2] == 0 && b[3] == 0x2A;
  if (!le && !be) return false;
  auto u16 = [&](size_t at) { return le ? le16(&b[at]) : be16(&b[at]); };
  auto u32 = [&](size_t at) { return le ? le32(&b[at]) : be32(&b[at]); };
  const size_t ifd = u32(4);  // the first image: the one a decoder reads
  if (ifd + 2 > b.size()) return false;
  const size_t n = u16(ifd);
  uint64_t width = 0, height = 0, tile_w = 0, tile_h = 0, rows_per_strip = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t e = ifd + 2 + 12 * i;
    if (e + 12 > b.size()) return false;
    const uint32_t tag = u16(e), type = u16(e + 2);
    uint64_t* field = tag == 256   ? &width
                      : tag == 257 ? &height
                      : tag == 278 ? &rows_per_strip
                      : tag == 322 ? &tile_w
                      : tag == 323 ? &tile_h
                                   : nullptr;
    if (!field) continue;
    // One SHORT or LONG each (TIFF 6.0 §8). Anything else, or a tag given twice, is read by
    // the decoder in a way of its own: the largest value counts, and a malformed entry none.
    if (u32(e + 4) != 1 || (type != 3 && type != 4)) return false;
    const uint64_t value = type == 3 ? u16(e + 8) : u32(e + 8);  // SHORT: left-justified
    *field = std::max(*field, value);
  }
  if (width == 0 || height == 0) return false;
  out->width = width;
  out->height = height;
  out->block_pixels = tile_w || tile_h ? tile_w * tile_h
                                       : width * std::min(rows_per_strip ? rows_per_strip : height, height);
  return true;
}

bool image_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out) {
  if (b.size() >= 1 && b[0] == 0x89) return png_header_size(b, out);
  if (b.size() >= 2 && b[0] == 0xFF && b[1] == 0xD8) return jpeg_header_size(b, out);
  if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') return bmp_header_size(b, out);
  if (b.size() >= 2 && b[0] == 'P') return pnm_header_size(b, out);
  return tiff_header_size(b, out);
}

}  // namespace gazeflow
