// Rasterising PDF and SVG pages with independent renderers (poppler's
// pdftoppm, librsvg's rsvg-convert; Debian packages poppler-utils and
// librsvg2-bin, installed by scripts/install-deps.sh), so tests can hold a
// vector page against the PNG the OSMesa path drew from the same calls.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "render/image.h"

namespace granudrag::render::test {

inline Image run_rasterizer(const std::string& command, const std::filesystem::path& png) {
  std::filesystem::remove(png);
  if (std::system((command + " 2>&1").c_str()) != 0)
    throw std::runtime_error("rasterizer failed: " + command);
  return read_png(png.string());
}

// The page at width x height pixels, white where nothing is drawn.
inline Image rasterize_svg(const std::filesystem::path& svg, int width, int height) {
  const std::filesystem::path png = svg.string() + ".rsvg.png";
  return run_rasterizer("rsvg-convert --background-color=white -w " + std::to_string(width) +
                            " -h " + std::to_string(height) + " -f png -o '" + png.string() +
                            "' '" + svg.string() + "'",
                        png);
}

inline Image rasterize_pdf(const std::filesystem::path& pdf, int width, int height) {
  const std::filesystem::path stem = pdf.string() + ".poppler";
  return run_rasterizer("pdftoppm -png -singlefile -scale-to-x " + std::to_string(width) +
                            " -scale-to-y " + std::to_string(height) + " '" + pdf.string() + "' '" +
                            stem.string() + "'",
                        stem.string() + ".png");
}

// Channels of a over b differing by more than `threshold` (0-255): the
// fraction of pixels with such a channel.
inline double fraction_beyond(const Image& a, const Image& b, int threshold) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("fraction_beyond: sizes differ");
  std::size_t n = 0;
  for (std::size_t p = 0; p < a.rgba.size(); p += 4) {
    bool beyond = false;
    for (int c = 0; c < 3; ++c)
      beyond = beyond || std::abs(int(a.rgba[p + c]) - int(b.rgba[p + c])) > threshold;
    n += beyond ? 1 : 0;
  }
  return double(n) / double(a.rgba.size() / 4);
}

// Pixels of `a` with no pixel of `b` within `radius` (a square) whose
// channels are all within `threshold` of them, as a share of all pixels, taken
// both ways (the larger). Renderers place anti-aliased edges up to a pixel
// apart and shade them differently; an element missing, moved or recoloured
// still shows.
inline double fraction_unmatched(const Image& a, const Image& b, int threshold, int radius = 1) {
  if (a.width != b.width || a.height != b.height)
    throw std::invalid_argument("fraction_unmatched: sizes differ");
  auto one_way = [&](const Image& p, const Image& q) {
    std::size_t n = 0;
    for (int y = 0; y < p.height; ++y)
      for (int x = 0; x < p.width; ++x) {
        const auto* c = p.pixel(x, y);
        bool found = false;
        for (int dy = -radius; dy <= radius && !found; ++dy)
          for (int dx = -radius; dx <= radius && !found; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u < 0 || v < 0 || u >= q.width || v >= q.height) continue;
            const auto* d = q.pixel(u, v);
            found = std::abs(int(c[0]) - int(d[0])) <= threshold &&
                    std::abs(int(c[1]) - int(d[1])) <= threshold &&
                    std::abs(int(c[2]) - int(d[2])) <= threshold;
          }
        n += found ? 0 : 1;
      }
    return double(n) / (double(p.width) * double(p.height));
  };
  return std::max(one_way(a, b), one_way(b, a));
}

}  // namespace granudrag::render::test
