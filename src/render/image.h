// RGBA8 images, PNG files and image comparison.
//
// An Image is 8-bit straight-alpha RGBA, row 0 at the top (the renderer flips
// glReadPixels' bottom-up rows before handing one out).
//
// PNG writing goes through libpng's classic interface so that the file is a
// pure function of the pixels: zlib level 6 (level 9 costs ten times the time
// for a few per cent), default adaptive filters, no tIME, tEXt or gAMA chunks;
// only IHDR, an optional pHYs (the dpi, a property of the figure, not of the
// run), IDAT and IEND. Opaque images are stored as RGB. Files are written to a
// temporary name in the target folder and renamed, so a reader never sees a
// half-written figure. Reading accepts any PNG libpng can decode and returns
// RGBA8 (through the simplified API).
//
// compare_images() gives the RMS difference over all RGBA channels on the
// 0-255 scale (what a figure regression test thresholds), the largest channel
// difference and the count of pixels that differ at all; diff_image() makes a
// picture of where they differ.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace granudrag::render {

struct Image {
  int width = 0;
  int height = 0;
  double dpi = 0.0;  // written as pHYs when > 0
  // Written as iTXt chunks (UTF-8 text under a Latin-1 keyword of 1-79
  // characters), in order: what a figure was made from.
  std::vector<std::pair<std::string, std::string>> text;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top

  Image() = default;
  Image(int w, int h, std::uint8_t fill = 0)
      : width(w), height(h), rgba(std::size_t(w) * std::size_t(h) * 4, fill) {}
  std::uint8_t* pixel(int x, int y) { return &rgba[(std::size_t(y) * width + x) * 4]; }
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(std::size_t(y) * width + x) * 4]; }
  bool same_pixels(const Image& o) const {
    return width == o.width && height == o.height && rgba == o.rgba;
  }
};

// PNG bytes of the image (throws std::runtime_error on failure).
std::vector<std::uint8_t> encode_png(const Image& image, int zlib_level = 6);
// Writes `size` bytes to path through a temporary file beside it (unique per
// process and call) and a rename, creating the folder: a reader sees the
// whole file or none. Throws std::runtime_error naming `who`.
void write_file_atomically(const std::string& path, const void* data, std::size_t size,
                           const char* who);
// Atomic write (temporary file + rename). Throws std::runtime_error.
void write_png(const Image& image, const std::string& path, int zlib_level = 6);
// Throws std::runtime_error when the file is missing or not a PNG.
Image read_png(const std::string& path);
Image decode_png(const std::vector<std::uint8_t>& bytes);

struct ImageDifference {
  double rms = 0.0;           // over all channels, 0-255 scale
  int max_abs = 0;            // largest channel difference
  std::size_t differing = 0;  // pixels with any channel different
};
// Throws std::invalid_argument when the sizes differ.
ImageDifference compare_images(const Image& a, const Image& b);
// Grey copy of `a` (lightened) with differing pixels in red, brightness
// proportional to the largest channel difference times `gain`.
Image diff_image(const Image& a, const Image& b, double gain = 4.0);
void write_diff_png(const Image& a, const Image& b, const std::string& path, double gain = 4.0);

}  // namespace granudrag::render
