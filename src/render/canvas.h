// Canvas: a figure page in physical units that records primitives, and its
// rendering to an Image.
//
// Units: a Canvas is W x H inches at a dpi; everything drawn on it is placed
// in typographic points (1/72 in), origin at the top-left corner, y down. Line
// widths, font sizes, marker sizes and dash lengths are in points too, so a
// figure keeps its look when rendered at 300 or 600 dpi. The paper's column is
// 3.4 in wide (kColumnWidthIn); figures use 300 dpi by default (1020 px).
//
// Drawing only records: primitives are converted to pixels and appended to a
// draw list (triangles, disk instances, glyph quads) in painter's order, with
// the current clip rectangle. Consecutive primitives of one kind and clip
// share one batch, so a snapshot of thousands of disks is one instanced draw.
// render() hands the list to the OSMesa backend (gl_context.h) and returns
// the pixels; recording needs no GL and any thread may build its own canvas.
// A Canvas itself is not synchronised: one thread per canvas.
//
// The same calls also record a resolution-independent list (VectorList: paths,
// strokes with their dashes, disks, cell images, glyph outlines, in pt) that
// save_pdf() and save_svg() write through cairo (vector.h), so the PNG, PDF
// and SVG of a figure come from one drawing code path.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "render/color.h"
#include "render/geometry.h"
#include "render/image.h"
#include "render/stroke.h"
#include "render/text.h"

namespace granudrag::render {

enum class Dash { solid, dashed, dotted, dash_dot, custom };

struct Stroke {
  Color color = colors::black;
  double width = 0.75;  // pt
  Dash dash = Dash::solid;
  // For Dash::custom: on, off, on, off ... in units of the line width.
  std::vector<double> pattern;
  Cap cap = Cap::butt;
  Join join = Join::miter;
  double miter_limit = 4.0;

  Stroke() = default;
  Stroke(Color c, double w, Dash d = Dash::solid) : color(c), width(w), dash(d) {}
  // The on/off pattern in units of the width (empty for solid).
  std::vector<double> dash_pattern() const;
};

struct Disk {
  Vec2 center;          // pt
  double radius = 1.0;  // pt
  Color fill = colors::black;
  Color outline = colors::transparent;
  double outline_width = 0.0;  // pt, drawn inside the radius
};

struct Segment {
  Vec2 a, b;            // pt
  double width = 0.75;  // pt
  Color color = colors::black;
};

struct ArrowStyle {
  Color color = colors::black;
  double width = 0.75;       // shaft, pt
  double head_length = 4.0;  // pt
  double head_width = 3.0;   // pt (full width of the head's base)
};

enum class HAlign { left, center, right };
enum class VAlign { baseline, top, middle, bottom };

struct TextStyle {
  Font font;
  Color color = colors::black;
  HAlign halign = HAlign::left;
  VAlign valign = VAlign::baseline;
  double angle_deg = 0.0;  // counter-clockwise on the page; 90 reads bottom to top

  TextStyle() = default;
  TextStyle(double size_pt, HAlign h = HAlign::left, VAlign v = VAlign::baseline)
      : halign(h), valign(v) {
    font.size_pt = size_pt;
  }
};

// Text measurement in points, origin at the left end of the baseline, y down.
struct TextMetrics {
  double advance = 0.0;
  double ascent = 0.0;   // above the baseline (cap height of the runs, raised scripts included)
  double descent = 0.0;  // below it
  Rect ink;              // the pixels the glyphs cover
  Rect box() const { return {0.0, -ascent, advance, descent}; }
};

// The recorded draw list (pixels, y down). Public for the backend and tests.
struct DrawList {
  struct TriVertex {
    float x, y;
    float r, g, b, a;
  };
  struct DiskInstance {
    float cx, cy, radius, outline_width;
    float fill[4];
    float line[4];
  };
  struct GlyphVertex {
    float x, y, u, v;
    float r, g, b, a;
  };
  enum class Kind { triangles, disks, glyphs };
  struct ClipRect {
    int x0, y0, x1, y1;  // px, y down, x1/y1 exclusive
  };
  struct Batch {
    Kind kind;
    int clip;  // index into clips
    int page;  // glyph atlas page (glyph batches)
    std::size_t first;
    std::size_t count;  // vertices (triangles, glyphs) or instances (disks)
  };

  int width = 0;
  int height = 0;
  Color background = colors::white;
  std::vector<TriVertex> tris;
  std::vector<DiskInstance> disks;
  std::vector<GlyphVertex> glyphs;
  std::vector<ClipRect> clips;
  std::vector<Batch> batches;
};

// The recorded page as vector operations (pt, origin top-left, y down), in
// painter's order. Public for the PDF/SVG writer and tests.
struct VectorList {
  struct PushClip {
    Rect rect;  // intersected with the enclosing clip
  };
  struct PopClip {};
  struct Fill {  // one closed polygon, non-zero winding
    std::vector<Vec2> points;
    Color color;
  };
  struct StrokePath {
    std::vector<Vec2> points;
    bool closed = false;
    Stroke stroke;
  };
  struct Shaded {  // triangles, colour interpolated between the vertices
    std::vector<Vec2> points;
    std::vector<Color> colors;
  };
  struct Cells {  // a grid of flat cells as an image: nx x ny, row 0 at rect.y0
    Rect rect;
    int nx = 0, ny = 0;
    std::vector<Color> colors;  // row-major, transparent where nothing is drawn
  };
  struct Disks {
    std::vector<Disk> disks;
  };
  struct Segments {
    std::vector<Segment> segments;
    Cap cap = Cap::butt;
  };
  struct Glyph {
    int face = 0;       // font_file(face)
    double size = 0.0;  // pt (em)
    std::uint32_t codepoint = 0;
    Vec2 origin;  // pen on the baseline, pt
  };
  struct Text {
    std::vector<Glyph> glyphs;
    Color color;
    double angle_deg = 0.0;  // counter-clockwise on the page, about each glyph's origin
  };
  using Op =
      std::variant<PushClip, PopClip, Fill, StrokePath, Shaded, Cells, Disks, Segments, Text>;

  double width = 0.0;   // pt
  double height = 0.0;  // pt
  Color background = colors::white;
  std::vector<Op> ops;
};

class Canvas {
 public:
  static constexpr double kColumnWidthIn = 3.4;
  static constexpr double kDefaultDpi = 300.0;

  Canvas(double width_in, double height_in, double dpi = kDefaultDpi,
         Color background = colors::white);
  // A column-wide figure of the given height.
  static Canvas column(double height_in, double dpi = kDefaultDpi) {
    return Canvas(kColumnWidthIn, height_in, dpi);
  }

  int width_px() const { return list_.width; }
  int height_px() const { return list_.height; }
  double dpi() const { return dpi_; }
  double px_per_pt() const { return dpi_ / 72.0; }
  double width_pt() const { return list_.width / px_per_pt(); }
  double height_pt() const { return list_.height / px_per_pt(); }
  Rect bounds() const { return {0.0, 0.0, width_pt(), height_pt()}; }

  // Clipping to rectangles in pt (nested clips intersect).
  void push_clip(const Rect& r);
  void pop_clip();

  void fill_rect(const Rect& r, Color fill);
  void stroke_rect(const Rect& r, const Stroke& s);
  void polygon(std::span<const Vec2> pts, Color fill);
  void polyline(std::span<const Vec2> pts, const Stroke& s, bool closed = false);
  void line(Vec2 a, Vec2 b, const Stroke& s);
  // Triangles with one colour per vertex (pt), 3 vertices each.
  void triangles(std::span<const Vec2> pts, std::span<const Color> colors);
  // A grid of flat-coloured cells: cell (i, j) spans [ex[i], ex[i+1]] x
  // [ey[j], ey[j+1]] (pt; each edge list monotone, either direction);
  // colors has ex.size()-1 by ey.size()-1 entries, i fastest. Transparent
  // cells are not drawn. In PDF/SVG the grid is one image, so neighbouring
  // cells show no seams.
  void cells(std::span<const double> ex, std::span<const double> ey, std::span<const Color> colors);
  void disk(Vec2 c, double r, Color fill, Color outline = colors::transparent,
            double outline_width = 0.0);
  void disks(std::span<const Disk> disks);
  void segments(std::span<const Segment> segs, Cap cap = Cap::butt);
  void arrow(Vec2 tail, Vec2 head, const ArrowStyle& style);

  // Draws markup text anchored at `anchor`; returns its box on the page (pt,
  // axis-aligned, the logical box of the rotated text joined with its ink).
  Rect text(Vec2 anchor, std::string_view markup, const TextStyle& style);
  TextMetrics measure(std::string_view markup, const Font& font) const;
  // The box text() would return, without drawing.
  Rect text_box(Vec2 anchor, std::string_view markup, const TextStyle& style) const;

  const DrawList& draw_list() const { return list_; }
  const VectorList& vector_list() const { return vector_; }
  // Renders through the process-wide OSMesa context (thread-safe, see gl_context.h).
  Image render() const;
  void save_png(const std::string& path) const;
  // The page as vector files (vector.h): same size in pt, text as outlines
  // of the DejaVu fonts, reproducible bytes.
  void save_pdf(const std::string& path) const;
  void save_svg(const std::string& path) const;

 private:
  Vec2 px(Vec2 pt) const { return pt * px_per_pt(); }
  int current_clip();
  void begin(DrawList::Kind kind, int page = -1);
  void push_tris_px(const std::vector<Vec2>& tris, Color c);
  void stroke_px(const std::vector<Vec2>& pts_px, bool closed, const Stroke& s);
  Rect place_text(Vec2 anchor, std::string_view markup, const TextStyle& style, bool draw);

  double dpi_;
  DrawList list_;
  VectorList vector_;
  std::vector<DrawList::ClipRect> clip_stack_;
  int clip_index_ = -1;  // clip of the last batch
};

}  // namespace granudrag::render
