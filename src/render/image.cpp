// PNG encoding/decoding with libpng and image comparison (see image.h).
#include "render/image.h"

#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace granudrag::render {

namespace {

struct MemoryWriter {
  std::vector<std::uint8_t>* out;
};

void write_to_vector(png_structp png, png_bytep data, png_size_t length) {
  auto* w = static_cast<MemoryWriter*>(png_get_io_ptr(png));
  w->out->insert(w->out->end(), data, data + length);
}

void flush_nothing(png_structp) {}

void error_fn(png_structp png, png_const_charp msg) {
  auto* buf = static_cast<char*>(png_get_error_ptr(png));
  if (buf) std::snprintf(buf, 256, "%s", msg);
  png_longjmp(png, 1);
}

void warning_fn(png_structp, png_const_charp) {}

bool is_opaque(const Image& im) {
  for (std::size_t i = 3; i < im.rgba.size(); i += 4)
    if (im.rgba[i] != 255) return false;
  return true;
}

// Everything that lives across setjmp is plain data owned by the caller, so a
// longjmp out of libpng skips no destructor.
bool encode_raw(const Image& image, int level, bool opaque, const std::vector<png_bytep>& rows,
                std::vector<std::uint8_t>& out, char* err) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, err, error_fn, warning_fn);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  MemoryWriter writer{&out};
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &writer, write_to_vector, flush_nothing);
  png_set_compression_level(png, level);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               opaque ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (image.dpi > 0.0) {
    const auto ppm = png_uint_32(std::lround(image.dpi / 0.0254));
    png_set_pHYs(png, info, ppm, ppm, PNG_RESOLUTION_METER);
  }
  std::vector<png_text> texts(image.text.size());
  for (std::size_t i = 0; i < image.text.size(); ++i) {
    png_text& t = texts[i];
    std::memset(&t, 0, sizeof t);
    t.compression = PNG_ITXT_COMPRESSION_NONE;
    t.key = const_cast<png_charp>(image.text[i].first.c_str());
    t.text = const_cast<png_charp>(image.text[i].second.c_str());
    t.itxt_length = image.text[i].second.size();
    t.lang = const_cast<png_charp>("");
    t.lang_key = const_cast<png_charp>("");
  }
  if (!texts.empty()) png_set_text(png, info, texts.data(), int(texts.size()));
  png_write_info(png, info);
  if (opaque) png_set_filler(png, 0, PNG_FILLER_AFTER);  // drop the alpha byte
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image, int zlib_level) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
    throw std::runtime_error("encode_png: image has no pixels or a wrong buffer size");
  std::vector<png_bytep> rows(std::size_t(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[std::size_t(y)] = const_cast<png_bytep>(image.pixel(0, y));
  std::vector<std::uint8_t> out;
  out.reserve(image.rgba.size() / 4);
  char err[256] = "unknown libpng error";
  if (!encode_raw(image, zlib_level, is_opaque(image), rows, out, err))
    throw std::runtime_error(std::string("encode_png: ") + err);
  return out;
}

void write_file_atomically(const std::string& path, const void* data, std::size_t size,
                           const char* who) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  // Unique per process and call, so concurrent writers never share a temporary.
  static std::atomic<unsigned long> counter{0};
  const fs::path tmp = target.string() + ".tmp." + std::to_string(long(::getpid())) + "." +
                       std::to_string(counter.fetch_add(1));
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(std::string(who) + ": cannot open " + tmp.string());
    f.write(static_cast<const char*>(data), std::streamsize(size));
    if (!f) throw std::runtime_error(std::string(who) + ": cannot write " + tmp.string());
  }
  fs::rename(tmp, target);
}

void write_png(const Image& image, const std::string& path, int zlib_level) {
  const std::vector<std::uint8_t> bytes = encode_png(image, zlib_level);
  write_file_atomically(path, bytes.data(), bytes.size(), "write_png");
}

namespace {
Image finish_read(png_image& pi, const char* what) {
  pi.format = PNG_FORMAT_RGBA;
  Image im(int(pi.width), int(pi.height));
  if (!png_image_finish_read(&pi, nullptr, im.rgba.data(), 0, nullptr)) {
    const std::string msg = pi.message;
    png_image_free(&pi);
    throw std::runtime_error(std::string(what) + ": " + msg);
  }
  return im;
}
}  // namespace

Image read_png(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("read_png: cannot open " + path);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                  std::istreambuf_iterator<char>());
  return decode_png(bytes);
}

Image decode_png(const std::vector<std::uint8_t>& bytes) {
  png_image pi;
  std::memset(&pi, 0, sizeof(pi));
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&pi, bytes.data(), bytes.size()))
    throw std::runtime_error(std::string("decode_png: ") + pi.message);
  Image im = finish_read(pi, "decode_png");
  // pHYs is not exposed by the simplified API; look for it by hand.
  for (std::size_t p = 8; p + 12 <= bytes.size();) {
    const std::uint32_t len = (std::uint32_t(bytes[p]) << 24) |
                              (std::uint32_t(bytes[p + 1]) << 16) |
                              (std::uint32_t(bytes[p + 2]) << 8) | bytes[p + 3];
    if (std::memcmp(&bytes[p + 4], "pHYs", 4) == 0 && len == 9 && p + 17 <= bytes.size()) {
      const std::uint8_t* d = &bytes[p + 8];
      const std::uint32_t ppx = (std::uint32_t(d[0]) << 24) | (std::uint32_t(d[1]) << 16) |
                                (std::uint32_t(d[2]) << 8) | d[3];
      if (d[8] == 1) im.dpi = std::round(ppx * 0.0254 * 100.0) / 100.0;
      break;
    }
    if (std::memcmp(&bytes[p + 4], "IDAT", 4) == 0) break;
    p += 12 + std::size_t(len);
  }
  return im;
}

ImageDifference compare_images(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("compare_images: sizes differ");
  ImageDifference d;
  double sum = 0.0;
  const std::size_t n = a.rgba.size();
  for (std::size_t p = 0; p < n; p += 4) {
    bool diff = false;
    for (int c = 0; c < 4; ++c) {
      const int e = int(a.rgba[p + c]) - int(b.rgba[p + c]);
      sum += double(e) * double(e);
      d.max_abs = std::max(d.max_abs, std::abs(e));
      diff = diff || e != 0;
    }
    d.differing += diff ? 1 : 0;
  }
  d.rms = n ? std::sqrt(sum / double(n)) : 0.0;
  return d;
}

Image diff_image(const Image& a, const Image& b, double gain) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("diff_image: sizes differ");
  Image out(a.width, a.height);
  out.dpi = a.dpi;
  for (std::size_t p = 0; p < a.rgba.size(); p += 4) {
    int m = 0;
    for (int c = 0; c < 4; ++c) m = std::max(m, std::abs(int(a.rgba[p + c]) - int(b.rgba[p + c])));
    if (m == 0) {
      const int grey =
          (int(a.rgba[p]) * 77 + int(a.rgba[p + 1]) * 150 + int(a.rgba[p + 2]) * 29) >> 8;
      const auto v = std::uint8_t(191 + grey / 4);  // faint context
      out.rgba[p] = out.rgba[p + 1] = out.rgba[p + 2] = v;
    } else {
      const int v = std::clamp(int(std::lround(64.0 + m * gain)), 64, 255);
      out.rgba[p] = std::uint8_t(v);
      out.rgba[p + 1] = 0;
      out.rgba[p + 2] = 0;
    }
    out.rgba[p + 3] = 255;
  }
  return out;
}

void write_diff_png(const Image& a, const Image& b, const std::string& path, double gain) {
  write_png(diff_image(a, b, gain), path);
}

}  // namespace granudrag::render
