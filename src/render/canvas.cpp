// Recording of primitives into the draw list (see canvas.h).
#include "render/canvas.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "render/gl_context.h"
#include "render/vector.h"

namespace granudrag::render {

std::vector<double> Stroke::dash_pattern() const {
  switch (dash) {
    case Dash::solid:
      return {};
    case Dash::dashed:
      return {5.0, 3.0};
    case Dash::dotted:
      return {0.0, 3.0};  // round-capped dots
    case Dash::dash_dot:
      return {4.0, 3.0, 0.0, 3.0};  // round caps
    case Dash::custom:
      return pattern;
  }
  return {};
}

Canvas::Canvas(double width_in, double height_in, double dpi, Color background) : dpi_(dpi) {
  if (!(width_in > 0.0) || !(height_in > 0.0) || !(dpi > 0.0))
    throw std::invalid_argument("Canvas: size and dpi must be positive");
  list_.width = int(std::lround(width_in * dpi));
  list_.height = int(std::lround(height_in * dpi));
  list_.background = background;
  // The vector page is the raster page, so both show the same crop.
  vector_.width = list_.width / px_per_pt();
  vector_.height = list_.height / px_per_pt();
  vector_.background = background;
}

void Canvas::push_clip(const Rect& r) {
  const double s = px_per_pt();
  DrawList::ClipRect c{int(std::floor(r.x0 * s)), int(std::floor(r.y0 * s)),
                       int(std::ceil(r.x1 * s)), int(std::ceil(r.y1 * s))};
  if (!clip_stack_.empty()) {
    const auto& p = clip_stack_.back();
    c = {std::max(c.x0, p.x0), std::max(c.y0, p.y0), std::min(c.x1, p.x1), std::min(c.y1, p.y1)};
  }
  clip_stack_.push_back(c);
  vector_.ops.emplace_back(VectorList::PushClip{r});
}

void Canvas::pop_clip() {
  if (clip_stack_.empty()) throw std::logic_error("Canvas::pop_clip without push_clip");
  clip_stack_.pop_back();
  vector_.ops.emplace_back(VectorList::PopClip{});
}

int Canvas::current_clip() {
  const DrawList::ClipRect c = clip_stack_.empty()
                                   ? DrawList::ClipRect{0, 0, list_.width, list_.height}
                                   : clip_stack_.back();
  if (!list_.clips.empty()) {
    const auto& l = list_.clips.back();
    if (l.x0 == c.x0 && l.y0 == c.y0 && l.x1 == c.x1 && l.y1 == c.y1)
      return int(list_.clips.size()) - 1;
  }
  list_.clips.push_back(c);
  return int(list_.clips.size()) - 1;
}

void Canvas::begin(DrawList::Kind kind, int page) {
  const int clip = current_clip();
  if (!list_.batches.empty()) {
    const auto& b = list_.batches.back();
    if (b.kind == kind && b.clip == clip && b.page == page) return;
  }
  std::size_t first = 0;
  switch (kind) {
    case DrawList::Kind::triangles:
      first = list_.tris.size();
      break;
    case DrawList::Kind::disks:
      first = list_.disks.size();
      break;
    case DrawList::Kind::glyphs:
      first = list_.glyphs.size();
      break;
  }
  list_.batches.push_back({kind, clip, page, first, 0});
}

void Canvas::push_tris_px(const std::vector<Vec2>& tris, Color c) {
  if (tris.empty()) return;
  begin(DrawList::Kind::triangles);
  for (const Vec2& p : tris) list_.tris.push_back({float(p.x), float(p.y), c.r, c.g, c.b, c.a});
  list_.batches.back().count = list_.tris.size() - list_.batches.back().first;
}

void Canvas::stroke_px(const std::vector<Vec2>& pts, bool closed, const Stroke& s) {
  detail::StrokeGeometry g;
  g.width = s.width * px_per_pt();
  g.cap = s.cap;
  g.join = s.join;
  g.miter_limit = s.miter_limit;
  std::vector<Vec2> tris;
  const std::vector<double> pat = s.dash_pattern();
  if (pat.empty()) {
    detail::stroke_polyline(pts, closed, g, tris);
  } else {
    std::vector<double> px_pat(pat.size());
    bool has_dots = false;
    for (std::size_t i = 0; i < pat.size(); ++i) {
      px_pat[i] = pat[i] * g.width;
      has_dots = has_dots || (i % 2 == 0 && pat[i] == 0.0);
    }
    if (has_dots) g.cap = Cap::round;
    for (const auto& piece : detail::dash_polyline(pts, closed, px_pat))
      detail::stroke_polyline(piece, false, g, tris);
  }
  push_tris_px(tris, s.color);
}

void Canvas::fill_rect(const Rect& r, Color fill) {
  const Vec2 a = px({r.x0, r.y0}), b = px({r.x1, r.y0}), c = px({r.x1, r.y1}), d = px({r.x0, r.y1});
  push_tris_px({a, b, c, a, c, d}, fill);
  vector_.ops.emplace_back(
      VectorList::Fill{{{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}}, fill});
}

void Canvas::stroke_rect(const Rect& r, const Stroke& s) {
  const Vec2 pts[4] = {{r.x0, r.y0}, {r.x1, r.y0}, {r.x1, r.y1}, {r.x0, r.y1}};
  polyline(pts, s, true);
}

void Canvas::polygon(std::span<const Vec2> pts, Color fill) {
  std::vector<Vec2> p;
  p.reserve(pts.size());
  for (const Vec2& q : pts) p.push_back(px(q));
  std::vector<Vec2> tris;
  detail::fill_polygon(p, tris);
  push_tris_px(tris, fill);
  vector_.ops.emplace_back(VectorList::Fill{{pts.begin(), pts.end()}, fill});
}

void Canvas::polyline(std::span<const Vec2> pts, const Stroke& s, bool closed) {
  std::vector<Vec2> p;
  p.reserve(pts.size());
  for (const Vec2& q : pts) p.push_back(px(q));
  stroke_px(p, closed, s);
  vector_.ops.emplace_back(VectorList::StrokePath{{pts.begin(), pts.end()}, closed, s});
}

void Canvas::line(Vec2 a, Vec2 b, const Stroke& s) {
  const Vec2 pts[2] = {a, b};
  polyline(pts, s, false);
}

void Canvas::triangles(std::span<const Vec2> pts, std::span<const Color> cols) {
  if (pts.size() != cols.size() || pts.size() % 3 != 0)
    throw std::invalid_argument("Canvas::triangles: need 3k points and as many colours");
  if (pts.empty()) return;
  begin(DrawList::Kind::triangles);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 p = px(pts[i]);
    const Color& c = cols[i];
    list_.tris.push_back({float(p.x), float(p.y), c.r, c.g, c.b, c.a});
  }
  list_.batches.back().count = list_.tris.size() - list_.batches.back().first;
  vector_.ops.emplace_back(
      VectorList::Shaded{{pts.begin(), pts.end()}, {cols.begin(), cols.end()}});
}

void Canvas::cells(std::span<const double> ex, std::span<const double> ey,
                   std::span<const Color> cols) {
  if (ex.size() < 2 || ey.size() < 2 || cols.size() != (ex.size() - 1) * (ey.size() - 1))
    throw std::invalid_argument("Canvas::cells: need nx+1, ny+1 edges and nx*ny colours");
  const std::size_t nx = ex.size() - 1, ny = ey.size() - 1;
  std::vector<Vec2> tris;
  for (std::size_t j = 0; j < ny; ++j) {
    for (std::size_t i = 0; i < nx; ++i) {
      const Color& c = cols[j * nx + i];
      if (c.a <= 0.0f) continue;
      const Vec2 a = px({ex[i], ey[j]}), b = px({ex[i + 1], ey[j]}),
                 cc = px({ex[i + 1], ey[j + 1]}), d = px({ex[i], ey[j + 1]});
      begin(DrawList::Kind::triangles);
      for (const Vec2& p : {a, b, cc, a, cc, d})
        list_.tris.push_back({float(p.x), float(p.y), c.r, c.g, c.b, c.a});
      list_.batches.back().count = list_.tris.size() - list_.batches.back().first;
    }
  }
  // The image: row 0 at the top of the page rectangle.
  VectorList::Cells v;
  v.nx = int(nx);
  v.ny = int(ny);
  const bool x_flip = ex.back() < ex.front(), y_flip = ey.back() < ey.front();
  v.rect = {std::min(ex.front(), ex.back()), std::min(ey.front(), ey.back()),
            std::max(ex.front(), ex.back()), std::max(ey.front(), ey.back())};
  v.colors.resize(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      v.colors[(y_flip ? ny - 1 - j : j) * nx + (x_flip ? nx - 1 - i : i)] = cols[j * nx + i];
  vector_.ops.emplace_back(std::move(v));
}

void Canvas::disk(Vec2 c, double r, Color fill, Color outline, double outline_width) {
  const Disk d{c, r, fill, outline, outline_width};
  disks(std::span<const Disk>(&d, 1));
}

void Canvas::disks(std::span<const Disk> ds) {
  if (ds.empty()) return;
  begin(DrawList::Kind::disks);
  const double s = px_per_pt();
  for (const Disk& d : ds) {
    if (!(d.radius > 0.0)) continue;
    DrawList::DiskInstance in{};
    in.cx = float(d.center.x * s);
    in.cy = float(d.center.y * s);
    in.radius = float(d.radius * s);
    in.outline_width = float(std::max(0.0, d.outline_width) * s);
    const Color line = d.outline_width > 0.0 ? d.outline : d.fill;
    in.fill[0] = d.fill.r;
    in.fill[1] = d.fill.g;
    in.fill[2] = d.fill.b;
    in.fill[3] = d.fill.a;
    in.line[0] = line.r;
    in.line[1] = line.g;
    in.line[2] = line.b;
    in.line[3] = line.a;
    list_.disks.push_back(in);
  }
  list_.batches.back().count = list_.disks.size() - list_.batches.back().first;
  vector_.ops.emplace_back(VectorList::Disks{{ds.begin(), ds.end()}});
}

void Canvas::segments(std::span<const Segment> segs, Cap cap) {
  if (segs.empty()) return;
  begin(DrawList::Kind::triangles);
  const double s = px_per_pt();
  std::vector<Vec2> tris;
  for (const Segment& g : segs) {
    const Vec2 a = px(g.a), b = px(g.b);
    const double h = 0.5 * g.width * s;
    tris.clear();
    if (cap == Cap::butt) {
      const Vec2 d = normalized(b - a);
      if (length(b - a) <= 0.0 || !(h > 0.0)) continue;
      const Vec2 o = perp(d) * h;
      tris = {a + o, b + o, b - o, a + o, b - o, a - o};
    } else {
      detail::StrokeGeometry geo;
      geo.width = 2.0 * h;
      geo.cap = cap;
      detail::stroke_polyline({a, b}, false, geo, tris);
    }
    const Color& c = g.color;
    for (const Vec2& p : tris) list_.tris.push_back({float(p.x), float(p.y), c.r, c.g, c.b, c.a});
  }
  list_.batches.back().count = list_.tris.size() - list_.batches.back().first;
  vector_.ops.emplace_back(VectorList::Segments{{segs.begin(), segs.end()}, cap});
}

void Canvas::arrow(Vec2 tail, Vec2 head, const ArrowStyle& st) {
  const double s = px_per_pt();
  const Vec2 t = px(tail), h = px(head);
  const double len = length(h - t);
  if (!(len > 0.0)) return;
  const Vec2 d = (h - t) * (1.0 / len);
  double hl = st.head_length * s, hw = 0.5 * st.head_width * s;
  if (hl > len) {  // short arrows get a proportionally smaller head
    hw *= len / hl;
    hl = len;
  }
  const Vec2 base = h - d * hl;
  // Shaft stops inside the head so the butt end is hidden.
  const Vec2 shaft_end = h - d * (0.6 * hl);
  std::vector<Vec2> tris;
  if (length(shaft_end - t) > 0.0) {
    detail::StrokeGeometry g;
    g.width = st.width * s;
    detail::stroke_polyline({t, shaft_end}, false, g, tris);
  }
  const Vec2 n = perp(d) * hw;
  tris.push_back(h);
  tris.push_back(base + n);
  tris.push_back(base - n);
  push_tris_px(tris, st.color);
  const double k = 1.0 / s;
  if (length(shaft_end - t) > 0.0)
    vector_.ops.emplace_back(
        VectorList::StrokePath{{t * k, shaft_end * k}, false, Stroke(st.color, st.width)});
  vector_.ops.emplace_back(VectorList::Fill{{h * k, (base + n) * k, (base - n) * k}, st.color});
}

TextMetrics Canvas::measure(std::string_view markup, const Font& font) const {
  const TextLayout l = layout_text(markup, font, dpi_);
  const double k = 1.0 / px_per_pt();
  TextMetrics m;
  m.advance = l.advance * k;
  m.ascent = l.ascent * k;
  m.descent = l.descent * k;
  m.ink = l.ink.is_empty() ? Rect::empty()
                           : Rect{l.ink.x0 * k, l.ink.y0 * k, l.ink.x1 * k, l.ink.y1 * k};
  return m;
}

Rect Canvas::text(Vec2 anchor, std::string_view markup, const TextStyle& style) {
  return place_text(anchor, markup, style, true);
}

Rect Canvas::text_box(Vec2 anchor, std::string_view markup, const TextStyle& style) const {
  return const_cast<Canvas*>(this)->place_text(anchor, markup, style, false);
}

Rect Canvas::place_text(Vec2 anchor, std::string_view markup, const TextStyle& st, bool draw) {
  const TextLayout l = layout_text(markup, st.font, dpi_);
  double ox = 0.0, oy = 0.0;
  switch (st.halign) {
    case HAlign::left:
      break;
    case HAlign::center:
      ox = -0.5 * l.advance;
      break;
    case HAlign::right:
      ox = -l.advance;
      break;
  }
  switch (st.valign) {
    case VAlign::baseline:
      break;
    case VAlign::top:
      oy = l.ascent;
      break;
    case VAlign::middle:
      oy = 0.5 * (l.ascent - l.descent);
      break;
    case VAlign::bottom:
      oy = -l.descent;
      break;
  }
  ox = std::round(ox);
  oy = std::round(oy);
  const double th = st.angle_deg * (M_PI / 180.0);
  double cs = std::cos(th), sn = std::sin(th);
  const double quarter = st.angle_deg / 90.0;
  const bool aligned = std::fabs(quarter - std::round(quarter)) < 1e-9;
  Vec2 a = px(anchor);
  if (aligned) {
    // Exact quarter turns: integer rotation, pixel-aligned anchor.
    cs = std::round(cs);
    sn = std::round(sn);
    a = {std::round(a.x), std::round(a.y)};
  }
  auto place = [&](double x, double y) {
    x += ox;
    y += oy;
    return Vec2{a.x + x * cs + y * sn, a.y - x * sn + y * cs};
  };
  Rect box = Rect::empty();
  for (Vec2 c : {place(0, -l.ascent), place(l.advance, -l.ascent), place(l.advance, l.descent),
                 place(0, l.descent)})
    box.include(c);
  if (!l.ink.is_empty()) {
    for (Vec2 c : {place(l.ink.x0, l.ink.y0), place(l.ink.x1, l.ink.y0), place(l.ink.x1, l.ink.y1),
                   place(l.ink.x0, l.ink.y1)})
      box.include(c);
  }
  if (draw) {
    VectorList::Text vt;
    vt.color = st.color;
    vt.angle_deg = aligned ? std::round(quarter) * 90.0 : st.angle_deg;
    const double k = 1.0 / px_per_pt();
    for (const PlacedGlyph& g : l.glyphs) {
      if (g.codepoint == ' ') continue;
      vt.glyphs.push_back({g.face, g.size_px * k, g.codepoint, place(g.pen_x, g.baseline) * k});
    }
    if (!vt.glyphs.empty()) vector_.ops.emplace_back(std::move(vt));
    const Color c = st.color;
    const float inv = 1.0f / float(kAtlasSize);
    for (const PlacedGlyph& g : l.glyphs) {
      if (g.page < 0) continue;
      begin(DrawList::Kind::glyphs, g.page);
      const Vec2 p00 = place(g.x, g.y), p10 = place(g.x + g.w, g.y),
                 p11 = place(g.x + g.w, g.y + g.h), p01 = place(g.x, g.y + g.h);
      const float u0 = g.atlas_x * inv, v0 = g.atlas_y * inv, u1 = (g.atlas_x + g.w) * inv,
                  v1 = (g.atlas_y + g.h) * inv;
      auto vtx = [&](Vec2 p, float u, float v) {
        list_.glyphs.push_back({float(p.x), float(p.y), u, v, c.r, c.g, c.b, c.a});
      };
      vtx(p00, u0, v0);
      vtx(p10, u1, v0);
      vtx(p11, u1, v1);
      vtx(p00, u0, v0);
      vtx(p11, u1, v1);
      vtx(p01, u0, v1);
      list_.batches.back().count = list_.glyphs.size() - list_.batches.back().first;
    }
  }
  const double k = 1.0 / px_per_pt();
  return {box.x0 * k, box.y0 * k, box.x1 * k, box.y1 * k};
}

Image Canvas::render() const {
  Image im = render_draw_list(list_);
  im.dpi = dpi_;
  return im;
}

void Canvas::save_png(const std::string& path) const {
  write_png(render(), path);
}

void Canvas::save_pdf(const std::string& path) const {
  write_vector(vector_, VectorFormat::pdf, path);
}

void Canvas::save_svg(const std::string& path) const {
  write_vector(vector_, VectorFormat::svg, path);
}

}  // namespace granudrag::render
