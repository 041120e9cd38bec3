// Replays a VectorList on a cairo PDF or SVG surface (see vector.h).
#include "render/vector.h"

#include <cairo-ft.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <stdexcept>

namespace granudrag::render {

namespace {

// Faces for outline text, opened once per process and never closed: cairo
// keeps font faces in its own caches, which may outlive any one page.
class OutlineFonts {
 public:
  static OutlineFonts& instance() {
    static OutlineFonts* fonts = new OutlineFonts();
    return *fonts;
  }
  std::mutex mutex;  // held while a page is written

  cairo_font_face_t* face(int index) {
    if (index < 0 || index > 3) throw std::out_of_range("vector: face index outside 0..3");
    Entry& e = faces_[index];
    if (!e.cairo) {
      const std::string path = font_file(index);
      if (FT_New_Face(lib_, path.c_str(), 0, &e.ft))
        throw std::runtime_error("vector: cannot open font " + path);
      e.cairo = cairo_ft_font_face_create_for_ft_face(e.ft, 0);
    }
    return e.cairo;
  }
  unsigned long glyph_index(int index, std::uint32_t cp) {
    face(index);
    return FT_Get_Char_Index(faces_[index].ft, cp);
  }

 private:
  OutlineFonts() {
    if (FT_Init_FreeType(&lib_)) throw std::runtime_error("vector: cannot initialise FreeType");
  }
  struct Entry {
    FT_Face ft = nullptr;
    cairo_font_face_t* cairo = nullptr;
  };
  FT_Library lib_ = nullptr;
  Entry faces_[4];
};

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void set_color(cairo_t* cr, const Color& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

bool same(const Color& a, const Color& b) {
  return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
}

void path(cairo_t* cr, const std::vector<Vec2>& pts, bool closed) {
  if (pts.empty()) return;
  cairo_move_to(cr, pts[0].x, pts[0].y);
  for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, pts[i].x, pts[i].y);
  if (closed) cairo_close_path(cr);
}

cairo_line_cap_t cap_of(Cap c) {
  switch (c) {
    case Cap::butt:
      return CAIRO_LINE_CAP_BUTT;
    case Cap::round:
      return CAIRO_LINE_CAP_ROUND;
    case Cap::square:
      return CAIRO_LINE_CAP_SQUARE;
  }
  return CAIRO_LINE_CAP_BUTT;
}

cairo_line_join_t join_of(Join j) {
  switch (j) {
    case Join::miter:
      return CAIRO_LINE_JOIN_MITER;
    case Join::bevel:
      return CAIRO_LINE_JOIN_BEVEL;
    case Join::round:
      return CAIRO_LINE_JOIN_ROUND;
  }
  return CAIRO_LINE_JOIN_MITER;
}

void stroke(cairo_t* cr, const VectorList::StrokePath& s) {
  if (s.points.size() < 2 || !(s.stroke.width > 0.0)) return;
  path(cr, s.points, s.closed);
  cairo_set_line_width(cr, s.stroke.width);
  Cap cap = s.stroke.cap;
  const std::vector<double> pat = s.stroke.dash_pattern();
  std::vector<double> dashes;
  for (std::size_t i = 0; i < pat.size(); ++i) {
    dashes.push_back(pat[i] * s.stroke.width);
    if (i % 2 == 0 && pat[i] == 0.0) cap = Cap::round;  // dots, as the raster path draws them
  }
  cairo_set_dash(cr, dashes.empty() ? nullptr : dashes.data(), int(dashes.size()), 0.0);
  cairo_set_line_cap(cr, cap_of(cap));
  cairo_set_line_join(cr, join_of(s.stroke.join));
  cairo_set_miter_limit(cr, s.stroke.miter_limit);
  set_color(cr, s.stroke.color);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

// Shaded triangles as a cairo mesh. PDF has mesh shadings; SVG has not, and
// cairo's SVG surface then rasterises the whole page, text included. For SVG
// the mesh is therefore drawn into an image of its own bounding box (at
// kMeshPxPerPt) and that image fills the triangles.
constexpr double kMeshPxPerPt = 4.0;

void shaded(cairo_t* cr, const VectorList::Shaded& s, bool raster_meshes) {
  // Flat triangles (one colour) are filled as paths, runs of one colour as one
  // path so that they show no seams; the others become one Gouraud mesh.
  const std::size_t n = s.points.size() / 3;
  std::size_t k = 0;
  while (k < n) {
    const Color* c = &s.colors[3 * k];
    const bool flat = same(c[0], c[1]) && same(c[0], c[2]);
    std::size_t end = k + 1;
    if (flat) {
      while (end < n) {
        const Color* d = &s.colors[3 * end];
        if (!(same(d[0], c[0]) && same(d[1], c[0]) && same(d[2], c[0]))) break;
        ++end;
      }
      for (std::size_t t = k; t < end; ++t)
        path(cr, {s.points[3 * t], s.points[3 * t + 1], s.points[3 * t + 2]}, true);
      set_color(cr, c[0]);
      cairo_fill(cr);
    } else {
      while (end < n) {
        const Color* d = &s.colors[3 * end];
        if (same(d[0], d[1]) && same(d[0], d[2])) break;
        ++end;
      }
      cairo_pattern_t* mesh = cairo_pattern_create_mesh();
      for (std::size_t t = k; t < end; ++t) {
        cairo_mesh_pattern_begin_patch(mesh);
        const Vec2* p = &s.points[3 * t];
        cairo_mesh_pattern_move_to(mesh, p[0].x, p[0].y);
        cairo_mesh_pattern_line_to(mesh, p[1].x, p[1].y);
        cairo_mesh_pattern_line_to(mesh, p[2].x, p[2].y);
        for (unsigned v = 0; v < 3; ++v) {
          const Color& cv = s.colors[3 * t + v];
          cairo_mesh_pattern_set_corner_color_rgba(mesh, v, cv.r, cv.g, cv.b, cv.a);
        }
        cairo_mesh_pattern_end_patch(mesh);
      }
      for (std::size_t t = k; t < end; ++t)
        path(cr, {s.points[3 * t], s.points[3 * t + 1], s.points[3 * t + 2]}, true);
      if (!raster_meshes) {
        cairo_set_source(cr, mesh);
        cairo_fill(cr);
      } else {
        Rect box = Rect::empty();
        for (std::size_t v = 3 * k; v < 3 * end; ++v) box.include(s.points[v]);
        const int w = std::max(1, int(std::ceil(box.width() * kMeshPxPerPt)));
        const int h = std::max(1, int(std::ceil(box.height() * kMeshPxPerPt)));
        cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
        cairo_t* ic = cairo_create(img);
        cairo_scale(ic, kMeshPxPerPt, kMeshPxPerPt);
        cairo_translate(ic, -box.x0, -box.y0);
        cairo_set_source(ic, mesh);
        cairo_paint(ic);
        cairo_destroy(ic);
        cairo_pattern_t* pattern = cairo_pattern_create_for_surface(img);
        cairo_matrix_t m;  // page pt -> image px
        cairo_matrix_init_scale(&m, kMeshPxPerPt, kMeshPxPerPt);
        cairo_matrix_translate(&m, -box.x0, -box.y0);
        cairo_pattern_set_matrix(pattern, &m);
        cairo_set_source(cr, pattern);
        cairo_fill(cr);
        cairo_pattern_destroy(pattern);
        cairo_surface_destroy(img);
      }
      cairo_pattern_destroy(mesh);
    }
    k = end;
  }
}

std::uint8_t byte(float v) {
  return std::uint8_t(std::lround(std::fmin(1.0f, std::fmax(0.0f, v)) * 255.0f));
}

// A cell grid as one image. PDF viewers honour nearest-neighbour sampling;
// SVG has no portable way to ask for it (renderers smooth images), so for SVG
// each cell becomes a block of `block` x `block` pixels, up to 4 px per pt,
// and the smoothing only touches the outermost pixel of each block.
void cells(cairo_t* cr, const VectorList::Cells& c, bool blocks) {
  if (c.nx < 1 || c.ny < 1 || !(c.rect.width() > 0.0) || !(c.rect.height() > 0.0)) return;
  const double cell_pt = std::max(c.rect.width() / c.nx, c.rect.height() / c.ny);
  const int block = blocks ? std::clamp(int(std::ceil(4.0 * cell_pt)), 1, 16) : 1;
  const int w = c.nx * block, h = c.ny * block;
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  cairo_surface_flush(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  const int stride = cairo_image_surface_get_stride(img);
  for (int py = 0; py < h; ++py) {
    const int j = py / block;
    auto* row = reinterpret_cast<std::uint32_t*>(data + std::ptrdiff_t(py) * stride);
    for (int px = 0; px < w; ++px) {
      const int i = px / block;
      const Color& col = c.colors[std::size_t(j) * std::size_t(c.nx) + std::size_t(i)];
      const std::uint32_t a = byte(col.a);
      // Premultiplied ARGB in native byte order, as cairo stores it.
      const auto pm = [&](float v) { return std::uint32_t((byte(v) * a + 127) / 255); };
      row[px] = (a << 24) | (pm(col.r) << 16) | (pm(col.g) << 8) | pm(col.b);
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_save(cr);
  cairo_translate(cr, c.rect.x0, c.rect.y0);
  cairo_scale(cr, c.rect.width() / w, c.rect.height() / h);
  cairo_set_source_surface(cr, img, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0.0, 0.0, w, h);
  cairo_fill(cr);
  cairo_restore(cr);
  cairo_surface_destroy(img);
}

void disks(cairo_t* cr, const VectorList::Disks& ds) {
  // Runs of plain disks of one colour form one path.
  const auto& v = ds.disks;
  std::size_t k = 0;
  while (k < v.size()) {
    const Disk& d = v[k];
    if (!(d.radius > 0.0)) {
      ++k;
      continue;
    }
    if (!(d.outline_width > 0.0)) {
      std::size_t end = k;
      while (end < v.size() && !(v[end].outline_width > 0.0) && same(v[end].fill, d.fill)) {
        const Disk& e = v[end];
        if (e.radius > 0.0) {
          cairo_new_sub_path(cr);
          cairo_arc(cr, e.center.x, e.center.y, e.radius, 0.0, 2.0 * M_PI);
        }
        ++end;
      }
      set_color(cr, d.fill);
      cairo_fill(cr);
      k = end;
      continue;
    }
    // The outline lies inside the radius, as in the raster path.
    const double w = std::min(d.outline_width, d.radius);
    if (d.radius - w > 0.0) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, d.center.x, d.center.y, d.radius - w, 0.0, 2.0 * M_PI);
      set_color(cr, d.fill);
      cairo_fill(cr);
    }
    cairo_new_sub_path(cr);
    cairo_arc(cr, d.center.x, d.center.y, d.radius - 0.5 * w, 0.0, 2.0 * M_PI);
    cairo_set_line_width(cr, w);
    set_color(cr, d.outline);
    cairo_stroke(cr);
    ++k;
  }
}

void segments(cairo_t* cr, const VectorList::Segments& s) {
  const auto& v = s.segments;
  cairo_set_line_cap(cr, cap_of(s.cap));
  std::size_t k = 0;
  while (k < v.size()) {
    std::size_t end = k;
    while (end < v.size() && v[end].width == v[k].width && same(v[end].color, v[k].color)) {
      cairo_move_to(cr, v[end].a.x, v[end].a.y);
      cairo_line_to(cr, v[end].b.x, v[end].b.y);
      ++end;
    }
    if (v[k].width > 0.0) {
      cairo_set_line_width(cr, v[k].width);
      set_color(cr, v[k].color);
      cairo_stroke(cr);
    } else {
      cairo_new_path(cr);
    }
    k = end;
  }
}

void text(cairo_t* cr, const VectorList::Text& t, OutlineFonts& fonts) {
  set_color(cr, t.color);
  const double th = -t.angle_deg * (M_PI / 180.0);  // y down: counter-clockwise is negative
  std::size_t k = 0;
  while (k < t.glyphs.size()) {
    const int face = t.glyphs[k].face;
    const double size = t.glyphs[k].size;
    std::vector<cairo_glyph_t> run;
    std::size_t end = k;
    while (end < t.glyphs.size() && t.glyphs[end].face == face && t.glyphs[end].size == size) {
      const auto& g = t.glyphs[end];
      run.push_back({fonts.glyph_index(face, g.codepoint), g.origin.x, g.origin.y});
      ++end;
    }
    cairo_set_font_face(cr, fonts.face(face));
    cairo_matrix_t m;
    cairo_matrix_init_rotate(&m, th);
    cairo_matrix_scale(&m, size, size);
    cairo_set_font_matrix(cr, &m);
    cairo_show_glyphs(cr, run.data(), int(run.size()));
    k = end;
  }
}

// cairo numbers the ids of an SVG document (surface7, image12, glyph3-1,
// clip2, ...) with counters shared by the whole process, so the same page
// written twice gets different ids. Renumbered here per kind in the order of
// first appearance; only tokens after id=" or # are ids (base64 image data
// is never touched).
std::string renumber_svg_ids(const std::string& svg) {
  static const std::regex id(R"((id="|#)([a-z]+)(\d+)(-\d+)?)");
  std::map<std::string, std::map<std::string, int>> seen;  // kind -> number -> new
  std::string out;
  out.reserve(svg.size());
  auto last = svg.cbegin();
  for (std::sregex_iterator it(svg.begin(), svg.end(), id), end; it != end; ++it) {
    const std::smatch& m = *it;
    out.append(last, m[0].first);
    auto& kind = seen[m[2].str()];
    const auto [pos, fresh] = kind.try_emplace(m[3].str(), int(kind.size()));
    out += m[1].str() + m[2].str() + std::to_string(pos->second) + m[4].str();
    last = m[0].second;
  }
  out.append(last, svg.cend());
  return out;
}

}  // namespace

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string vector_bytes(const VectorList& page, VectorFormat format,
                         const VectorMetadata& metadata) {
  OutlineFonts& fonts = OutlineFonts::instance();
  std::lock_guard<std::mutex> lock(fonts.mutex);
  std::string out;
  cairo_surface_t* surface = nullptr;
  if (format == VectorFormat::pdf) {
    surface = cairo_pdf_surface_create_for_stream(append_bytes, &out, page.width, page.height);
    // A fixed date: cairo would stamp the time of the run, and a figure's
    // bytes must depend on its data only.
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATE_DATE, "2000-01-01T00:00:00Z");
    cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_CREATOR, "granudrag");
    if (!metadata.title.empty())
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_TITLE, metadata.title.c_str());
    if (!metadata.subject.empty())
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_SUBJECT, metadata.subject.c_str());
    if (!metadata.keywords.empty())
      cairo_pdf_surface_set_metadata(surface, CAIRO_PDF_METADATA_KEYWORDS,
                                     metadata.keywords.c_str());
  } else {
    surface = cairo_svg_surface_create_for_stream(append_bytes, &out, page.width, page.height);
    cairo_svg_surface_restrict_to_version(surface, CAIRO_SVG_VERSION_1_1);
  }
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("vector: cannot create the surface: ") +
                             cairo_status_to_string(cairo_surface_status(surface)));
  cairo_t* cr = cairo_create(surface);
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_WINDING);
  if (page.background.a > 0.0f) {
    set_color(cr, page.background);
    cairo_paint(cr);
  }
  for (const VectorList::Op& op : page.ops) {
    if (const auto* c = std::get_if<VectorList::PushClip>(&op)) {
      cairo_save(cr);
      cairo_rectangle(cr, c->rect.x0, c->rect.y0, c->rect.width(), c->rect.height());
      cairo_clip(cr);
    } else if (std::holds_alternative<VectorList::PopClip>(op)) {
      cairo_restore(cr);
    } else if (const auto* f = std::get_if<VectorList::Fill>(&op)) {
      if (f->points.size() >= 3) {
        path(cr, f->points, true);
        set_color(cr, f->color);
        cairo_fill(cr);
      }
    } else if (const auto* s = std::get_if<VectorList::StrokePath>(&op)) {
      stroke(cr, *s);
    } else if (const auto* sh = std::get_if<VectorList::Shaded>(&op)) {
      shaded(cr, *sh, format == VectorFormat::svg);
    } else if (const auto* ce = std::get_if<VectorList::Cells>(&op)) {
      cells(cr, *ce, format == VectorFormat::svg);
    } else if (const auto* d = std::get_if<VectorList::Disks>(&op)) {
      disks(cr, *d);
    } else if (const auto* g = std::get_if<VectorList::Segments>(&op)) {
      segments(cr, *g);
    } else if (const auto* t = std::get_if<VectorList::Text>(&op)) {
      text(cr, *t, fonts);
    }
  }
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t finished = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (drawn != CAIRO_STATUS_SUCCESS || finished != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(
        std::string("vector: cairo failed: ") +
        cairo_status_to_string(drawn != CAIRO_STATUS_SUCCESS ? drawn : finished));
  if (format == VectorFormat::pdf) return out;
  out = renumber_svg_ids(out);
  std::string desc;
  for (const std::string* f : {&metadata.title, &metadata.subject, &metadata.keywords})
    if (!f->empty()) desc += (desc.empty() ? "" : "\n") + xml_escaped(*f);
  if (!desc.empty()) {
    const auto tag_end = out.find('>', out.find("<svg"));
    if (tag_end != std::string::npos) out.insert(tag_end + 1, "\n<desc>" + desc + "</desc>");
  }
  return out;
}

void write_vector(const VectorList& page, VectorFormat format, const std::string& path) {
  const std::string bytes = vector_bytes(page, format, {});
  write_file_atomically(path, bytes.data(), bytes.size(), "write_vector");
}

}  // namespace granudrag::render
