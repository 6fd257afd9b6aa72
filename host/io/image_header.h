// The image size a PNG, JPEG, BMP, PNM or TIFF file declares, read from its header before any
// decoder allocates for it: a 60-byte file may claim 30000 x 30000 pixels, and OpenCV 4.6
// allocates what its limit allows (2^30 pixels, set from the environment when the library
// loads) before it finds the data missing. OpenCV has no header-only read, hence this.
#pragma once
#include <cstdint>
#include <vector>

namespace gazeflow {

struct ImageHeaderSize {
  uint64_t width = 0, height = 0;
  // A tiled or stripped TIFF's decoding buffer: the tile (or width x rows per strip), in pixels.
  uint64_t block_pixels = 0;
};

// False when the header is cut short or declares no size (the decoders would fail as well).
bool png_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out);
bool jpeg_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out);
bool bmp_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out);
bool pnm_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out);
bool tiff_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out);

// By the file's signature; false for any other format.
bool image_header_size(const std::vector<unsigned char>& b, ImageHeaderSize* out);

}  // namespace gazeflow
