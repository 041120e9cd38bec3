// FreeType glyph cache, atlas pages and the label markup layout (see text.h).
#include "render/text.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace granudrag::render {

namespace {

std::string g_font_dir = "/usr/share/fonts/truetype/dejavu";

struct GlyphEntry {
  int page = -1;
  int ax = 0, ay = 0, w = 0, h = 0;
  int left = 0, top = 0;  // bitmap offset from the pen (top: up, FreeType's sign)
  double advance = 0.0;   // px, unhinted
};

struct Page {
  std::vector<std::uint8_t> pixels =
      std::vector<std::uint8_t>(std::size_t(kAtlasSize) * kAtlasSize, 0);
  int shelf_x = 1, shelf_y = 1, shelf_h = 0;
  std::uint64_t generation = 0;
};

struct FaceInfo {
  FT_Face face = nullptr;
  long current_size = -1;  // 26.6 px
  double cap_em = 0.73;    // cap height / em
  double desc_em = 0.24;   // descender depth / em
};

class FontCache {
 public:
  std::mutex mutex;

  static FontCache& instance() {
    static FontCache* cache = new FontCache();  // lives for the process
    return *cache;
  }

  // Face index: family * 2 + bold.
  FaceInfo& face(int index) {
    FaceInfo& f = faces_[index];
    if (!f.face) open(index);
    return f;
  }

  void set_size(FaceInfo& f, long size26) {
    if (f.current_size == size26) return;
    if (FT_Set_Char_Size(f.face, 0, size26, 72, 72))
      throw std::runtime_error("FreeType: cannot set the character size");
    f.current_size = size26;
  }

  bool has_char(int index, std::uint32_t cp) {
    return FT_Get_Char_Index(face(index).face, cp) != 0;
  }

  const GlyphEntry& glyph(int index, long size26, std::uint32_t cp) {
    const auto key = std::make_tuple(index, size26, cp);
    auto it = glyphs_.find(key);
    if (it != glyphs_.end()) return it->second;
    FaceInfo& f = face(index);
    set_size(f, size26);
    const FT_UInt gi = FT_Get_Char_Index(f.face, cp);
    if (FT_Load_Glyph(f.face, gi, FT_LOAD_DEFAULT | FT_LOAD_TARGET_LIGHT))
      throw std::runtime_error("FreeType: cannot load a glyph");
    FT_GlyphSlot slot = f.face->glyph;
    GlyphEntry e;
    e.advance = double(slot->linearHoriAdvance) / 65536.0;
    if (slot->format != FT_GLYPH_FORMAT_BITMAP && FT_Render_Glyph(slot, FT_RENDER_MODE_LIGHT))
      throw std::runtime_error("FreeType: cannot render a glyph");
    const FT_Bitmap& bm = slot->bitmap;
    e.w = int(bm.width);
    e.h = int(bm.rows);
    e.left = slot->bitmap_left;
    e.top = slot->bitmap_top;
    if (e.w > 0 && e.h > 0) {
      place(e);
      Page& p = pages_[std::size_t(e.page)];
      for (int r = 0; r < e.h; ++r) {
        const std::uint8_t* src = bm.buffer + std::ptrdiff_t(r) * bm.pitch;
        std::copy(src, src + e.w,
                  &p.pixels[std::size_t(e.ay + r) * kAtlasSize + std::size_t(e.ax)]);
      }
      ++p.generation;
    }
    return glyphs_.emplace(key, e).first->second;
  }

  double kerning(int index, long size26, std::uint32_t left, std::uint32_t right) {
    FaceInfo& f = face(index);
    if (!FT_HAS_KERNING(f.face)) return 0.0;
    set_size(f, size26);
    FT_Vector d;
    if (FT_Get_Kerning(f.face, FT_Get_Char_Index(f.face, left), FT_Get_Char_Index(f.face, right),
                       FT_KERNING_UNFITTED, &d))
      return 0.0;
    return double(d.x) / 64.0;
  }

  int page_count() const { return int(pages_.size()); }
  AtlasPageView page(int i) const {
    const Page& p = pages_.at(std::size_t(i));
    return {p.pixels.data(), p.generation};
  }

 private:
  FontCache() {
    if (FT_Init_FreeType(&lib_)) throw std::runtime_error("FreeType: cannot initialise");
  }

  void open(int index) {
    const std::string path = font_file(index);
    FaceInfo& f = faces_[index];
    if (FT_New_Face(lib_, path.c_str(), 0, &f.face))
      throw std::runtime_error("FreeType: cannot open font " + path);
    const double upem = f.face->units_per_EM;
    if (FT_Load_Char(f.face, 'H', FT_LOAD_NO_SCALE) == 0) {
      FT_BBox box;
      FT_Outline_Get_CBox(&f.face->glyph->outline, &box);
      f.cap_em = double(box.yMax) / upem;
    }
    f.desc_em = -double(f.face->descender) / upem;
  }

  void place(GlyphEntry& e) {
    if (e.w + 2 > kAtlasSize || e.h + 2 > kAtlasSize)
      throw std::runtime_error("text: glyph larger than an atlas page");
    if (pages_.empty()) pages_.emplace_back();
    Page* p = &pages_.back();
    if (p->shelf_x + e.w + 1 > kAtlasSize) {  // next shelf
      p->shelf_y += p->shelf_h + 1;
      p->shelf_x = 1;
      p->shelf_h = 0;
    }
    if (p->shelf_y + e.h + 1 > kAtlasSize) {  // next page
      pages_.emplace_back();
      p = &pages_.back();
    }
    e.page = int(pages_.size()) - 1;
    e.ax = p->shelf_x;
    e.ay = p->shelf_y;
    p->shelf_x += e.w + 1;
    p->shelf_h = std::max(p->shelf_h, e.h);
  }

  FT_Library lib_ = nullptr;
  FaceInfo faces_[4];
  std::map<std::tuple<int, long, std::uint32_t>, GlyphEntry> glyphs_;
  std::vector<Page> pages_;
};

// Command names and their code points.
const std::unordered_map<std::string_view, std::uint32_t>& symbols() {
  static const std::unordered_map<std::string_view, std::uint32_t> m = {
      {"alpha", 0x3B1},      {"beta", 0x3B2},       {"gamma", 0x3B3},     {"delta", 0x3B4},
      {"epsilon", 0x3F5},    {"varepsilon", 0x3B5}, {"zeta", 0x3B6},      {"eta", 0x3B7},
      {"theta", 0x3B8},      {"vartheta", 0x3D1},   {"iota", 0x3B9},      {"kappa", 0x3BA},
      {"lambda", 0x3BB},     {"mu", 0x3BC},         {"nu", 0x3BD},        {"xi", 0x3BE},
      {"pi", 0x3C0},         {"varpi", 0x3D6},      {"rho", 0x3C1},       {"varrho", 0x3F1},
      {"sigma", 0x3C3},      {"varsigma", 0x3C2},   {"tau", 0x3C4},       {"upsilon", 0x3C5},
      {"phi", 0x3D5},        {"varphi", 0x3C6},     {"chi", 0x3C7},       {"psi", 0x3C8},
      {"omega", 0x3C9},      {"Gamma", 0x393},      {"Delta", 0x394},     {"Theta", 0x398},
      {"Lambda", 0x39B},     {"Xi", 0x39E},         {"Pi", 0x3A0},        {"Sigma", 0x3A3},
      {"Upsilon", 0x3A5},    {"Phi", 0x3A6},        {"Psi", 0x3A8},       {"Omega", 0x3A9},
      {"times", 0xD7},       {"pm", 0xB1},          {"mp", 0x2213},       {"cdot", 0xB7},
      {"infty", 0x221E},     {"approx", 0x2248},    {"sim", 0x223C},      {"simeq", 0x2243},
      {"leq", 0x2264},       {"le", 0x2264},        {"geq", 0x2265},      {"ge", 0x2265},
      {"neq", 0x2260},       {"propto", 0x221D},    {"partial", 0x2202},  {"nabla", 0x2207},
      {"degree", 0xB0},      {"circ", 0x2218},      {"langle", 0x27E8},   {"rangle", 0x27E9},
      {"ell", 0x2113},       {"hbar", 0x210F},      {"to", 0x2192},       {"rightarrow", 0x2192},
      {"leftarrow", 0x2190}, {"cdots", 0x22EF},     {"ldots", 0x2026},    {"prime", 0x2032},
      {"minus", 0x2212},     {"perp", 0x22A5},      {"parallel", 0x2225}, {"sqrt", 0x221A},
      {"sum", 0x2211},       {"int", 0x222B},       {"AA", 0xC5},         {"vert", 0x7C}};
  return m;
}

struct Style {
  int face = 0;  // family * 2 + bold
  double size_px = 10.0;
  double shift = 0.0;  // baseline raise, px (up positive)
};

class Layouter {
 public:
  Layouter(FontCache& fc, std::string_view s, TextLayout& out) : fc_(fc), s_(s), out_(out) {}

  void run(const Style& base) {
    note_metrics(base);
    parse_sequence(base, false);
    out_.advance = pen_;
  }

 private:
  static long size26(double px) { return std::max(1L, long(std::lround(px * 64.0))); }

  void note_metrics(const Style& st) {
    const FaceInfo& f = fc_.face(st.face);
    out_.ascent = std::max(out_.ascent, f.cap_em * st.size_px + st.shift);
    out_.descent = std::max(out_.descent, f.desc_em * st.size_px - st.shift);
  }

  static std::uint32_t decode_utf8(std::string_view s, std::size_t& pos) {
    const auto c = static_cast<unsigned char>(s[pos++]);
    if (c < 0x80) return c;
    int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
    std::uint32_t cp = c & (0x3F >> extra);
    for (int i = 0; i < extra && pos < s.size(); ++i)
      cp = (cp << 6) | (static_cast<unsigned char>(s[pos++]) & 0x3F);
    return cp;
  }

  void emit(std::uint32_t cp, const Style& st) {
    int face = st.face;
    if (cp != ' ' && !fc_.has_char(face, cp)) {
      const int alt = face ^ 2;  // the other family, same weight
      if (fc_.has_char(alt, cp)) face = alt;
    }
    const long sz = size26(st.size_px);
    if (prev_cp_ && prev_face_ == face && prev_size_ == sz)
      pen_ += fc_.kerning(face, sz, prev_cp_, cp);
    const GlyphEntry& g = fc_.glyph(face, sz, cp);
    PlacedGlyph pg;
    pg.codepoint = cp;
    pg.baseline = -int(std::lround(st.shift));
    pg.face = face;
    pg.size_px = double(sz) / 64.0;
    pg.pen_x = int(std::lround(pen_));
    if (g.page >= 0) {
      pg.page = g.page;
      pg.atlas_x = g.ax;
      pg.atlas_y = g.ay;
      pg.w = g.w;
      pg.h = g.h;
      pg.x = int(std::lround(pen_)) + g.left;
      pg.y = pg.baseline - g.top;
      out_.ink.include(Rect{double(pg.x), double(pg.y), double(pg.x + pg.w), double(pg.y + pg.h)});
    }
    out_.glyphs.push_back(pg);
    pen_ += g.advance;
    prev_cp_ = cp;
    prev_face_ = face;
    prev_size_ = sz;
  }

  void break_kerning() { prev_cp_ = 0; }

  // End of the atom starting at p (a group, a command or one character).
  std::size_t atom_end(std::size_t p) const {
    if (p >= s_.size()) return p;
    const char c = s_[p];
    if (c == '{') {
      int depth = 0;
      for (std::size_t q = p; q < s_.size(); ++q) {
        if (s_[q] == '\\') {
          ++q;
          continue;
        }
        if (s_[q] == '{') ++depth;
        if (s_[q] == '}' && --depth == 0) return q + 1;
      }
      return s_.size();
    }
    if (c == '\\') {
      std::size_t q = p + 1;
      if (q < s_.size() && !std::isalpha(static_cast<unsigned char>(s_[q]))) return q + 1;
      while (q < s_.size() && std::isalpha(static_cast<unsigned char>(s_[q]))) ++q;
      // \bf{..} and friends take their group along.
      const std::string_view name = s_.substr(p + 1, q - p - 1);
      if ((name == "bf" || name == "rm" || name == "mathrm" || name == "mathbf" || name == "text" ||
           name == "textbf") &&
          q < s_.size() && s_[q] == '{')
        return atom_end(q);
      return q;
    }
    std::size_t q = p;
    decode_utf8(s_, q);
    return q;
  }

  void script(const Style& parent, bool sup, bool stacked) {
    Style sc = parent;
    sc.size_px = parent.size_px * 0.7;
    sc.shift = parent.shift + (sup ? 0.38 : -(stacked ? 0.26 : 0.17)) * parent.size_px;
    note_metrics(sc);
    break_kerning();
    parse_atom(sc);
    break_kerning();
  }

  void parse_sequence(const Style& st, bool in_group) {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '}') {
        ++pos_;
        if (in_group) return;
        continue;  // stray brace: ignore
      }
      if (c == '^' || c == '_') {
        ++pos_;
        const bool sup = c == '^';
        const std::size_t end = atom_end(pos_);
        const bool stacked = end < s_.size() && s_[end] == (sup ? '_' : '^');
        const double start = pen_;
        script(st, sup, stacked);
        if (stacked) {
          const double end1 = pen_;
          pen_ = start;
          ++pos_;  // the second operator
          script(st, !sup, true);
          pen_ = std::max(pen_, end1);
        }
        continue;
      }
      parse_atom(st);
    }
  }

  void parse_group_or_atom(const Style& st) {
    if (pos_ < s_.size() && s_[pos_] == '{') {
      ++pos_;
      parse_sequence(st, true);
    } else {
      parse_atom(st);
    }
  }

  void parse_atom(const Style& st) {
    if (pos_ >= s_.size()) return;
    const char c = s_[pos_];
    if (c == '{') {
      ++pos_;
      parse_sequence(st, true);
      return;
    }
    if (c == '$') {
      ++pos_;
      return;
    }
    if (c == '\\') {
      ++pos_;
      if (pos_ >= s_.size()) return;
      const char d = s_[pos_];
      if (!std::isalpha(static_cast<unsigned char>(d))) {
        ++pos_;
        if (d == ',') {
          pen_ += st.size_px / 6.0;
          break_kerning();
          return;
        }
        if (d == ';') {
          pen_ += st.size_px * 0.28;
          break_kerning();
          return;
        }
        if (d == ' ') {
          emit(' ', st);
          return;
        }
        emit(std::uint32_t(static_cast<unsigned char>(d)), st);  // \\ \{ \} \_ \^ \$
        return;
      }
      const std::size_t start = pos_;
      while (pos_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      const std::string_view name = s_.substr(start, pos_ - start);
      if (name == "bf" || name == "mathbf" || name == "textbf") {
        Style b = st;
        b.face = st.face | 1;
        parse_group_or_atom(b);
        return;
      }
      if (name == "rm" || name == "mathrm" || name == "text") {
        parse_group_or_atom(st);
        return;
      }
      if (name == "quad") {
        pen_ += st.size_px;
        break_kerning();
        return;
      }
      const auto& sym = symbols();
      auto it = sym.find(name);
      if (it != sym.end()) {
        emit(it->second, st);
        return;
      }
      emit('\\', st);
      for (char ch : name) emit(std::uint32_t(ch), st);
      return;
    }
    if (c == '-' && pos_ + 1 < s_.size() &&
        (std::isdigit(static_cast<unsigned char>(s_[pos_ + 1])) || s_[pos_ + 1] == '.')) {
      ++pos_;
      emit(0x2212, st);
      return;
    }
    emit(decode_utf8(s_, pos_), st);
  }

  FontCache& fc_;
  std::string_view s_;
  TextLayout& out_;
  std::size_t pos_ = 0;
  double pen_ = 0.0;
  std::uint32_t prev_cp_ = 0;
  int prev_face_ = -1;
  long prev_size_ = -1;
};

}  // namespace

std::string font_file(int face) {
  static const char* const names[4] = {"DejaVuSans.ttf", "DejaVuSans-Bold.ttf", "DejaVuSerif.ttf",
                                       "DejaVuSerif-Bold.ttf"};
  if (face < 0 || face > 3) throw std::out_of_range("font_file: face index outside 0..3");
  return g_font_dir + "/" + names[face];
}

void set_font_directory(const std::string& dir) {
  FontCache& fc = FontCache::instance();
  std::lock_guard<std::mutex> lock(fc.mutex);
  g_font_dir = dir;
}

TextLayout layout_text(std::string_view markup, const Font& font, double dpi) {
  if (!(font.size_pt > 0.0) || !(dpi > 0.0)) throw std::invalid_argument("layout_text: bad size");
  FontCache& fc = FontCache::instance();
  std::lock_guard<std::mutex> lock(fc.mutex);
  TextLayout out;
  Style base;
  base.face = (font.family == FontFamily::serif ? 2 : 0) + (font.bold ? 1 : 0);
  base.size_px = font.size_pt * dpi / 72.0;
  Layouter(fc, markup, out).run(base);
  return out;
}

int atlas_page_count() {
  FontCache& fc = FontCache::instance();
  std::lock_guard<std::mutex> lock(fc.mutex);
  return fc.page_count();
}

namespace detail {
void lock_atlas() {
  FontCache::instance().mutex.lock();
}
void unlock_atlas() {
  FontCache::instance().mutex.unlock();
}
AtlasPageView atlas_page_unlocked(int page) {
  return FontCache::instance().page(page);
}
}  // namespace detail

}  // namespace granudrag::render
