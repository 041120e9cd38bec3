// Text: FreeType glyphs from the DejaVu fonts, a small TeX-like label markup,
// layout with measurement, and the glyph atlas the GPU samples.
//
// Why this way: figure labels need Greek letters, sub/superscripts and a
// measured bounding box (so layout code can avoid overlaps), but not a full
// typesetter. Layout happens on the CPU in pixels at the figure's dpi, each
// glyph snapped to whole pixels so unrotated text is drawn texel-for-pixel and
// the measured ink box equals the drawn pixels. Glyph bitmaps are rendered once
// per (face, pixel size, glyph) into 1024 x 1024 8-bit atlas pages shared by
// the whole process; the renderer uploads a page again only when it has grown.
//
// Markup (see docs/rendering.md):
//   x^2  x^{10}  x_i  x_{drag}  F^*_{drag} (scripts stack)  \rho \vartheta ...
//   \bf{..} bold group, \rm{..} / \mathrm{..} plain group, {..} group,
//   \, thin space, \  (backslash space) a space, \times \pm \cdot \infty ...,
//   escapes \\ \{ \} \_ \^ \$; '$' is ignored so TeX-style "$V^*$" works;
//   '-' directly before a digit or '.' is set as a minus sign (U+2212).
// Unknown commands are set literally (visible, so mistakes show).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "render/geometry.h"

namespace granudrag::render {

enum class FontFamily { sans, serif };

struct Font {
  FontFamily family = FontFamily::sans;
  bool bold = false;
  double size_pt = 8.0;
};

// Directory holding DejaVuSans.ttf, DejaVuSans-Bold.ttf, DejaVuSerif.ttf and
// DejaVuSerif-Bold.ttf. Default /usr/share/fonts/truetype/dejavu; must be set
// before the first text is laid out.
void set_font_directory(const std::string& dir);

struct PlacedGlyph {
  int page = -1;    // atlas page (-1: nothing to draw, e.g. a space)
  int atlas_x = 0;  // bitmap position in the page
  int atlas_y = 0;
  int w = 0;  // bitmap size in pixels
  int h = 0;
  int x = 0;         // bitmap top-left relative to the layout origin, px,
  int y = 0;         // y down (origin: left end of the main baseline)
  int baseline = 0;  // baseline of this glyph relative to the main one (px, y down)
  std::uint32_t codepoint = 0;
  // For outline (vector) output: the face (family * 2 + bold, see
  // font_file), the pixel size the bitmap was rendered at, and the pen
  // position on the glyph's baseline (px, relative to the layout origin).
  int face = 0;
  double size_px = 0.0;
  int pen_x = 0;
};

// The font file of a face index (family * 2 + bold) in the font directory.
std::string font_file(int face);

struct TextLayout {
  std::vector<PlacedGlyph> glyphs;
  double advance = 0.0;      // px, pen travel
  double ascent = 0.0;       // px above the main baseline: cap height of every run
  double descent = 0.0;      // px below it: font descender of every run
  Rect ink = Rect::empty();  // union of glyph bitmaps, px relative to origin
};

TextLayout layout_text(std::string_view markup, const Font& font, double dpi);

// Atlas access for the renderer.
constexpr int kAtlasSize = 1024;
struct AtlasPageView {
  const std::uint8_t* pixels = nullptr;  // kAtlasSize^2, row 0 = atlas_y 0
  std::uint64_t generation = 0;          // grows whenever a glyph is added
};
int atlas_page_count();
// Calls fn(view) with the font lock held.
template <class Fn>
void with_atlas_page(int page, Fn&& fn);

namespace detail {
void lock_atlas();
void unlock_atlas();
AtlasPageView atlas_page_unlocked(int page);
}  // namespace detail

template <class Fn>
void with_atlas_page(int page, Fn&& fn) {
  detail::lock_atlas();
  try {
    fn(detail::atlas_page_unlocked(page));
  } catch (...) {
    detail::unlock_atlas();
    throw;
  }
  detail::unlock_atlas();
}

}  // namespace granudrag::render
