// PDF and SVG pages (render/vector.h): reproducible bytes, and the same page
// as the PNG when an independent renderer (poppler, librsvg) rasterises them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "render/render.h"
#include "render/vector.h"
#include "test_util.h"
#include "vector_raster.h"

namespace granudrag::render {
namespace {

namespace fs = std::filesystem;

// Every kind of operation: fills, strokes (solid, dashed, dotted), a flat
// triangle, cells, disks with and without outline, segments, an arrow, text
// upright and rotated, and a clip that cuts a disk.
constexpr double kDpi = 100.0;

Canvas sample_page() {
  Canvas c(3.0, 2.0, kDpi);  // 216 x 144 pt, 300 x 200 px
  c.fill_rect({10, 10, 60, 40}, Color::hex(0x0072b2));
  const Vec2 zig[] = {{70, 20}, {90, 40}, {110, 20}, {130, 40}};
  c.polyline(zig, Stroke(colors::black, 1.5));
  c.line({10, 55}, {130, 55}, Stroke(Color::hex(0xd55e00), 1.0, Dash::dashed));
  c.line({10, 62}, {130, 62}, Stroke(Color::hex(0x009e73), 1.2, Dash::dotted));
  const Vec2 tri[] = {{140, 10}, {200, 10}, {170, 50}};
  const Color flat[] = {Color::hex(0x999999), Color::hex(0x999999), Color::hex(0x999999)};
  c.triangles(tri, flat);
  const double ex[] = {10, 30, 50, 70}, ey[] = {100, 85, 70};  // y edges descending
  const Color cells[] = {Color::hex(0x440154), Color::hex(0x3b528b), Color::hex(0x21918c),
                         Color::hex(0x5ec962), colors::transparent,  Color::hex(0xfde725)};
  c.cells(ex, ey, cells);
  c.disk({100, 85}, 12, Color::hex(0xcc79a7));
  c.disk({130, 85}, 10, colors::white, colors::black, 1.5);
  const Segment segs[] = {{{150, 70}, {200, 100}, 2.0, colors::black},
                          {{150, 100}, {200, 70}, 1.0, Color::hex(0xe69f00)}};
  c.segments(segs);
  c.arrow({10, 130}, {80, 120}, ArrowStyle{});
  c.text({90, 130}, "V^*_{drag} = 0.05 \\pm 1", TextStyle(9.0));
  TextStyle up(8.0, HAlign::center, VAlign::middle);
  up.angle_deg = 90.0;
  c.text({205, 60}, "\\sigma_{xy}", up);
  c.push_clip({120, 100, 140, 140});
  c.disk({140, 120}, 15, Color::hex(0x56b4e9));
  c.pop_clip();
  return c;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(GRANUDRAG_BINARY_DIR) / "vector-tests";
  fs::create_directories(dir);
  return dir / name;
}

TEST(Vector, BytesAreReproducibleAndUndated) {
  const Canvas c = sample_page();
  const std::string pdf = vector_bytes(c.vector_list(), VectorFormat::pdf);
  const std::string svg = vector_bytes(c.vector_list(), VectorFormat::svg);
  EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_EQ(pdf, vector_bytes(sample_page().vector_list(), VectorFormat::pdf));
  EXPECT_EQ(svg, vector_bytes(sample_page().vector_list(), VectorFormat::svg));
  EXPECT_NE(pdf.find("/CreationDate (20000101000000Z)"), std::string::npos);
  // The page size is the PNG's, in pt.
  EXPECT_NE(svg.find("width=\"216pt\""), std::string::npos);
  EXPECT_NE(svg.find("height=\"144pt\""), std::string::npos);
  // Text is text (glyph outlines), not a picture of the page.
  EXPECT_NE(svg.find("<symbol overflow=\"visible\" id=\"glyph0-1\""), std::string::npos);
}

// The same page through three renderers: OSMesa's PNG, poppler and librsvg.
// They differ only by anti-aliasing and glyph hinting at edges.
TEST(Vector, IndependentRenderersDrawThePageThePngShows) {
  const Canvas c = sample_page();
  const Image png = c.render();
  const fs::path pdf = scratch("sample.pdf"), svg = scratch("sample.svg");
  c.save_pdf(pdf.string());
  c.save_svg(svg.string());
  for (const auto& [name, image] :
       {std::pair{"pdf", test::rasterize_pdf(pdf, png.width, png.height)},
        std::pair{"svg", test::rasterize_svg(svg, png.width, png.height)}}) {
    ASSERT_EQ(image.width, png.width) << name;
    ASSERT_EQ(image.height, png.height) << name;
    const ImageDifference d = compare_images(png, image);
    const double beyond = test::fraction_beyond(png, image, 64);
    std::printf("[vector] %s against the PNG: RMS %.2f, %.2f%% of pixels beyond 64\n", name, d.rms,
                100.0 * beyond);
    write_diff_png(png, image, scratch(std::string("sample.") + name + ".diff.png").string());
    EXPECT_LT(d.rms, 8.0) << name;
    EXPECT_LT(beyond, 0.01) << name;
    // Interiors are exact colours: the filled rectangle, a cell, the disk.
    for (auto [x, y, hex] : {std::tuple{35.0, 25.0, 0x0072b2u},
                             {20.0, 95.0, 0x440154u},
                             {60.0, 75.0, 0xfde725u},
                             {100.0, 85.0, 0xcc79a7u}}) {
      const auto* p = image.pixel(int(x * kDpi / 72), int(y * kDpi / 72));
      const Color want = Color::hex(hex);
      EXPECT_NEAR(p[0], want.r * 255, 2) << name << " at " << x << ", " << y;
      EXPECT_NEAR(p[1], want.g * 255, 2) << name << " at " << x << ", " << y;
      EXPECT_NEAR(p[2], want.b * 255, 2) << name << " at " << x << ", " << y;
    }
    // The transparent cell is not drawn; the clip cuts the disk at x = 140.
    const auto* hole = image.pixel(int(40 * kDpi / 72), int(75 * kDpi / 72));
    EXPECT_EQ(hole[0], 255) << name;
    const auto* cut = image.pixel(int(146 * kDpi / 72), int(120 * kDpi / 72));
    EXPECT_EQ(cut[2], 255) << name;
    EXPECT_EQ(cut[0], 255) << name;
  }
}

// Gouraud triangles: OpenGL interpolates barycentrically, PDF and cairo's
// meshes as Coons patches, so interiors differ by a few levels; the colour
// at each corner and at the centroid (one third of each) must agree.
TEST(Vector, ShadedTrianglesKeepTheirCornerColours) {
  Canvas c(2.0, 2.0, kDpi);
  const Vec2 tri[] = {{10, 10}, {134, 10}, {72, 134}};
  const Color tc[] = {Color::hex(0xff0000), Color::hex(0x00ff00), Color::hex(0x0000ff)};
  c.triangles(tri, tc);
  const Image png = c.render();
  const fs::path pdf = scratch("shaded.pdf"), svg = scratch("shaded.svg");
  c.save_pdf(pdf.string());
  c.save_svg(svg.string());
  for (const Image& im : {test::rasterize_pdf(pdf, png.width, png.height),
                          test::rasterize_svg(svg, png.width, png.height)}) {
    // Near the corners (a few pt inside) and at the centroid (72, 51.3).
    for (auto [x, y] : {std::pair{20.0, 14.0}, {124.0, 14.0}, {72.0, 124.0}, {72.0, 51.3}}) {
      const auto* a = png.pixel(int(x * kDpi / 72), int(y * kDpi / 72));
      const auto* b = im.pixel(int(x * kDpi / 72), int(y * kDpi / 72));
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(a[ch], b[ch], 24) << x << ", " << y << " ch " << ch;
    }
  }
}

// Text sits where the PNG has it: the ink box of a label agrees to a pixel
// or two (the raster glyphs are hinted and snapped to pixels, the outlines
// are not).
TEST(Vector, TextLandsOnTheRasterGlyphs) {
  Canvas c(2.0, 0.5, 300.0);
  c.text({10, 20}, "F_{drag}/(\\pi d) = 0.872", TextStyle(10.0));
  const Image png = c.render();
  const fs::path svg = scratch("text.svg"), pdf = scratch("text.pdf");
  c.save_svg(svg.string());
  c.save_pdf(pdf.string());
  const test::PixelBox want = test::ink_box(png, 96);
  for (const Image& im : {test::rasterize_svg(svg, png.width, png.height),
                          test::rasterize_pdf(pdf, png.width, png.height)}) {
    const test::PixelBox got = test::ink_box(im, 96);
    EXPECT_NEAR(got.x0, want.x0, 2);
    EXPECT_NEAR(got.x1, want.x1, 3);
    EXPECT_NEAR(got.y0, want.y0, 2);
    EXPECT_NEAR(got.y1, want.y1, 2);
  }
}

}  // namespace
}  // namespace granudrag::render
