#include "figures/stress_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

namespace granudrag::figures {

using namespace render;

namespace {
const std::string kFitPrefix = "fit:";
const std::string kStressPrefix = "stress:";

bool starts_with(const std::string& s, const std::string& p) {
  return s.compare(0, p.size(), p) == 0;
}
}  // namespace

std::vector<pipeline::StageInput> stress_figure_inputs(const io::Config& config, int needs) {
  std::vector<pipeline::StageInput> out;
  const auto points = experiment_points(config, {kStressExperiment}, "fit");
  if (points.empty()) return out;
  const SweepPoint& p = points.front();  // the paper has one stress point
  if (needs & kNeedFit) out.push_back({kFitPrefix + p.name, "fit", p.overrides});
  if (needs & kNeedStress) out.push_back({kStressPrefix + p.name, "stress", p.overrides});
  return out;
}

StressArtifacts stress_artifacts(const pipeline::StageContext& ctx, int needs,
                                 const std::string& figure) {
  StressArtifacts a;
  for (const auto& n : ctx.input_names()) {
    if (starts_with(n, kFitPrefix)) {
      a.fit = &ctx.input(n);
      a.point = n.substr(kFitPrefix.size());
    } else if (starts_with(n, kStressPrefix)) {
      a.stress = &ctx.input(n);
      a.point = n.substr(kStressPrefix.size());
    }
  }
  if (((needs & kNeedFit) && !a.fit) || ((needs & kNeedStress) && !a.stress))
    throw std::runtime_error(figure + ": the configuration has no experiment '" +
                             std::string(kStressExperiment) +
                             "' with target fit, whose first point this figure draws");
  return a;
}

double stress_unit(const io::ArtifactData& stress) {
  return stress.scalar("F_drag") / (std::numbers::pi * 1.0);
}

std::vector<Tick> pi_ticks() {
  return {{-std::numbers::pi, "\\minus\\pi", true},
          {-0.5 * std::numbers::pi, "\\minus\\pi/2", true},
          {0.0, "0", true},
          {0.5 * std::numbers::pi, "\\pi/2", true},
          {std::numbers::pi, "\\pi", true}};
}

ScalarField grid_field(const io::ArtifactData& a, const std::string& dataset, double scale) {
  const auto& gx = a.f64(io::coordinate_name(dataset, "x"));
  const auto& gy = a.f64(io::coordinate_name(dataset, "y"));
  const auto& v = a.f64(dataset);
  if (gx.empty() || gy.empty() || v.size() != gx.size() * gy.size())
    throw std::invalid_argument("field " + dataset + " does not match the x, y of its group");
  ScalarField f(int(gx.size()), int(gy.size()), gx.front(), gx.back(), gy.front(), gy.back());
  for (std::size_t k = 0; k < v.size(); ++k) f.values[k] = v[k] * scale;
  return f;
}

ScalarField symmetric_xy(const io::ArtifactData& stress, double scale) {
  ScalarField f = grid_field(stress, "field/sigma_xy", 0.5 * scale);
  const ScalarField g = grid_field(stress, "field/sigma_yx", 0.5 * scale);
  for (std::size_t k = 0; k < f.values.size(); ++k) f.values[k] += g.values[k];
  return f;
}

ScalarField crop(const ScalarField& f, double half_x, double half_y) {
  int i0 = f.nx, i1 = -1, j0 = f.ny, j1 = -1;
  for (int i = 0; i < f.nx; ++i)
    if (std::abs(f.x(i)) <= half_x + 1e-9) i0 = std::min(i0, i), i1 = std::max(i1, i);
  for (int j = 0; j < f.ny; ++j)
    if (std::abs(f.y(j)) <= half_y + 1e-9) j0 = std::min(j0, j), j1 = std::max(j1, j);
  if (i1 < i0 || j1 < j0) throw std::invalid_argument("crop: no node inside the window");
  ScalarField c(i1 - i0 + 1, j1 - j0 + 1, f.x(i0), f.x(i1), f.y(j0), f.y(j1));
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) c.at(i - i0, j - j0) = f.at(i, j);
  return c;
}

Stroke level_stroke(double level, const std::vector<double>& levels) {
  std::vector<double> mags;
  for (double l : levels) mags.push_back(std::abs(l));
  std::sort(mags.begin(), mags.end());
  mags.erase(std::unique(mags.begin(), mags.end()), mags.end());
  const auto rank =
      double(std::lower_bound(mags.begin(), mags.end(), std::abs(level)) - mags.begin());
  const double t = mags.size() > 1 ? rank / double(mags.size() - 1) : 1.0;  // 0 smallest, 1 largest
  const float grey = float(0.35 * (1.0 - t));
  Stroke st(Color{grey, grey, grey, 1.0f}, 0.45 + 0.45 * t, level < 0 ? Dash::dashed : Dash::solid);
  return st;
}

std::string sci_markup(double v, int digits) {
  if (v == 0.0) return "0";
  char buf[64];
  // The shortest mantissa (at most `digits` decimals) that gives v back.
  int used = digits;
  for (int k = 0; k <= digits; ++k) {
    std::snprintf(buf, sizeof buf, "%.*e", k, v);
    if (std::abs(std::strtod(buf, nullptr) - v) <= 1e-12 * std::abs(v)) {
      used = k;
      break;
    }
  }
  std::snprintf(buf, sizeof buf, "%.*e", used, v);
  std::string s = buf;
  const auto e = s.find('e');
  const int exponent = std::stoi(s.substr(e + 1));
  std::string m = s.substr(0, e);
  if (exponent == 0) return m;
  return m + "\\times10^{" + std::to_string(exponent) + "}";
}

ScalarField display_field(const ScalarField& f, int factor) {
  // Missing nodes next to finite ones take their mean (twice), so that the
  // cells along an intruder's edge are coloured up to the drawn disk.
  ScalarField g = f;
  for (int pass = 0; pass < 2; ++pass) {
    ScalarField h = g;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        if (std::isfinite(g.at(i, j))) continue;
        double sum = 0.0;
        int n = 0;
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int a = i + di, b = j + dj;
            if (a < 0 || b < 0 || a >= g.nx || b >= g.ny || !std::isfinite(g.at(a, b))) continue;
            sum += g.at(a, b);
            ++n;
          }
        if (n) h.at(i, j) = sum / n;
      }
    g = std::move(h);
  }
  if (factor <= 1 || g.nx < 2 || g.ny < 2) return g;
  // Bilinear on a grid `factor` times finer whose cells tile the same area
  // as the coarse cells (edge values held constant).
  const double dx = g.dx(), dy = g.dy();
  const int nx = g.nx * factor, ny = g.ny * factor;
  const double fx = dx / factor, fy = dy / factor;
  ScalarField out(nx, ny, g.x0 - 0.5 * dx + 0.5 * fx, g.x1 + 0.5 * dx - 0.5 * fx,
                  g.y0 - 0.5 * dy + 0.5 * fy, g.y1 + 0.5 * dy - 0.5 * fy);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double u = std::clamp((out.x(i) - g.x0) / dx, 0.0, double(g.nx - 1));
      const double w = std::clamp((out.y(j) - g.y0) / dy, 0.0, double(g.ny - 1));
      const int i0 = std::min(int(u), g.nx - 2), j0 = std::min(int(w), g.ny - 2);
      const double a = u - i0, b = w - j0;
      out.at(i, j) = (1 - a) * (1 - b) * g.at(i0, j0) + a * (1 - b) * g.at(i0 + 1, j0) +
                     (1 - a) * b * g.at(i0, j0 + 1) + a * b * g.at(i0 + 1, j0 + 1);
    }
  return out;
}

double robust_vmax(const ScalarField& f, double Delta, double D) {
  std::vector<double> a;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const double v = f.at(i, j), x = f.x(i), y = f.y(j);
      if (!std::isfinite(v)) continue;
      if (std::hypot(x, y - 0.5 * Delta) < 0.5 * D || std::hypot(x, y + 0.5 * Delta) < 0.5 * D)
        continue;
      a.push_back(std::abs(v));
    }
  if (a.empty()) return 1.0;
  std::sort(a.begin(), a.end());
  const double q = a[std::min(a.size() - 1, std::size_t(std::floor(0.99 * double(a.size() - 1))))];
  if (!(q > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(q)) - 1.0);
  return std::ceil(q / p - 1e-9) * p;
}

// ---------------------------------------------------------------- field maps

namespace {

constexpr double kPad = 3.0;       // page edge, pt
constexpr double kHGap = 5.0;      // between columns, pt
constexpr double kVGap = 6.0;      // between rows, pt
constexpr double kBarGap = 5.0;    // right frame to colour bar, pt
constexpr double kBarWidth = 6.0;  // pt
constexpr double kTitle = 11.0;    // column titles, pt
constexpr double kKeyRow = 10.5;   // one line of the contour key, pt

std::vector<Tick> window_ticks(double half) {
  // Few labels: the panels are narrow.
  const double step = nice_step(0.0, half, 1);
  std::vector<Tick> t;
  for (int k = -int(std::floor(half / step + 1e-9)); k <= int(std::floor(half / step + 1e-9)); ++k)
    t.push_back({k * step, format_tick(k * step, step), true});
  return t;
}

void setup_axes(Panel& p, const FieldFigureSpec& s, bool bottom, bool left) {
  p.x_axis(-s.half_x, s.half_x).y_axis(-s.half_y, s.half_y);
  p.x_ticks(window_ticks(s.half_x));
  if (bottom) p.x_label("x/d");
  if (left) p.y_label("y/d");
}

AxesStyle axes_style(bool bottom, bool left) {
  AxesStyle st;
  st.x_tick_labels = bottom;
  st.y_tick_labels = left;
  return st;
}

// The contour key: per row "(a)  -- 5x10^-2  - - 2x10^-3 ...", wrapped at
// x_max. Widths are measured at a fixed 300 dpi so that the layout in points
// (and the wrapping) is the same at every dpi. Draws on `cv` when `draw`;
// returns the number of lines.
int contour_key(Canvas& cv, const FieldFigureSpec& s, double x_min, double x_max, double y0,
                bool draw) {
  static const Canvas ref(1.0, 1.0, 300.0);
  TextStyle ts(7.0, HAlign::left, VAlign::middle);
  int lines = 0;
  for (const auto& row : s.rows) {
    const std::vector<double>* levels = nullptr;
    for (const auto& m : row.maps)
      if (!m.levels.empty()) levels = &m.levels;
    if (!levels) continue;
    double yc = y0 + (lines + 0.5) * kKeyRow;
    ++lines;
    double indent = x_min;
    if (!row.key_prefix.empty()) {
      if (draw) cv.text({x_min, yc}, row.key_prefix, ts);
      indent = x_min + ref.text_box({0.0, 0.0}, row.key_prefix, ts).x1 + 5.0;
    }
    double x = indent;
    for (std::size_t k = 0; k < levels->size(); ++k) {
      const std::string label = sci_markup((*levels)[k]);
      const double width = 21.0 + ref.text_box({0.0, 0.0}, label, ts).x1;
      if (x > indent && x + width > x_max) {
        x = indent;
        yc += kKeyRow;
        ++lines;
      }
      if (draw) {
        cv.line({x, yc}, {x + 18.0, yc}, level_stroke((*levels)[k], *levels));
        cv.text({x + 21.0, yc}, label, ts);
      }
      x += width + 8.0;
    }
  }
  return lines;
}

}  // namespace

FigureFiles draw_field_figure(const PageStyle& page, const FieldFigureSpec& s,
                              io::ArtifactData& extra) {
  const std::size_t rows = s.rows.size();
  std::size_t cols = 0;
  for (const auto& r : s.rows) cols = std::max(cols, r.maps.size());
  if (rows == 0 || cols == 0) throw std::invalid_argument("draw_field_figure: nothing to draw");

  // Margins measured on a scratch page: what a bottom-left panel's labels
  // need, and what the widest colour bar needs.
  Canvas scratch(page.width_in, 10.0, 300.0);  // layout in points, the same at every dpi
  const Rect probe{100.0, 100.0, 200.0, 200.0};
  Panel pp(scratch, probe);
  setup_axes(pp, s, true, true);
  const Rect ab = pp.axes_box(axes_style(true, true));
  const double left = probe.x0 - ab.x0, bottom = ab.y1 - probe.y1;
  const double top = std::max(0.0, probe.y0 - ab.y0);
  double bar_extent = kBarWidth;
  for (const auto& r : s.rows) {
    const Rect bar{300.0, 100.0, 300.0 + kBarWidth, 200.0};
    const Rect b = colorbar(scratch, bar, ColorMap::diverging(), -r.vmax, r.vmax, r.bar_label);
    bar_extent = std::max(bar_extent, b.x1 - bar.x0);
  }
  const double W = page.width_in * 72.0;
  const double w =
      (W - 2 * kPad - left - double(cols - 1) * kHGap - kBarGap - bar_extent) / double(cols);
  if (!(w > 20.0)) throw std::invalid_argument("draw_field_figure: the page is too narrow");
  const double h = w * s.half_y / s.half_x;  // true aspect ratio
  const double title = s.column_titles.empty() ? 0.0 : kTitle;
  const double maps_y1 = kPad + title + top + double(rows) * h + double(rows - 1) * kVGap + bottom;
  const int key_lines = contour_key(scratch, s, kPad, W - kPad, 0.0, false);
  const double H = maps_y1 + (key_lines ? 2.0 + kKeyRow * key_lines : 0.0) + kPad;

  Canvas canvas(page.width_in, H / 72.0, page.dpi);
  std::vector<Disk> intruders;
  for (double yc : {0.5 * s.Delta, -0.5 * s.Delta})
    intruders.push_back({{0.0, yc}, 0.5 * s.D, Color::hex(0xd9d9d9), colors::black, 0.6});

  for (std::size_t r = 0; r < rows; ++r) {
    const FieldRow& row = s.rows[r];
    const double y0 = kPad + title + top + double(r) * (h + kVGap);
    double right = 0.0;
    for (std::size_t c = 0; c < row.maps.size(); ++c) {
      const FieldMap& m = row.maps[c];
      const double x0 = kPad + left + double(c) * (w + kHGap);
      Panel p(canvas, {x0, y0, x0 + w, y0 + h});
      const bool is_bottom = r + 1 == rows, is_left = c == 0;
      setup_axes(p, s, is_bottom, is_left);
      p.field(display_field(m.field), ColorMap::diverging(), -row.vmax, row.vmax);
      for (double level : m.levels) p.contours(m.field, level, level_stroke(level, m.levels));
      p.disks(intruders);
      if (m.airy_cut) {
        // The cut: x = 0 between the intruders' near edges.
        const double y_edge = 0.5 * s.Delta - 0.5 * s.D;
        const Vec2 a = p.map(0.0, y_edge), b = p.map(0.0, -y_edge);
        TextStyle cs(5.5, HAlign::left, VAlign::middle);
        const Vec2 at{a.x + 0.09 * w, 0.5 * (a.y + b.y)};
        const Rect box = canvas.text_box(at, "cut \\vartheta = \\pm\\pi", cs);
        canvas.fill_rect(box.inset(-1.0), colors::white.with_alpha(0.85f));
        canvas.text(at, "cut \\vartheta = \\pm\\pi", cs);
        ArrowStyle as;
        as.width = 0.5;
        as.head_length = 2.5;
        as.head_width = 2.0;
        canvas.arrow({box.x0 - 1.0, at.y}, {a.x + 1.5, at.y}, as);
      }
      p.draw_axes(axes_style(is_bottom, is_left));
      // Tags above the y tick labels, left of the frame.
      if (!m.tag.empty())
        canvas.text({kPad, y0 - 2.5}, m.tag, TextStyle(8.0, HAlign::left, VAlign::top));
      if (!m.layout_name.empty())
        PlotFrame::of(p, canvas, false, false).store(extra, m.layout_name);
      if (r == 0 && c < s.column_titles.size())
        canvas.text({x0 + 0.5 * w, kPad + title - 2.0}, s.column_titles[c],
                    TextStyle(8.0, HAlign::center, VAlign::bottom));
      right = x0 + w;
    }
    // Extension triangles where a map of the row goes beyond the scale.
    bool over = false, under = false;
    for (const auto& m : row.maps)
      for (double v : m.field.values)
        if (std::isfinite(v)) {
          over = over || v > row.vmax;
          under = under || v < -row.vmax;
        }
    const double tri = kBarWidth;  // triangle height, pt
    const double bx0 = right + kBarGap, bx1 = bx0 + kBarWidth;
    const Rect bar{bx0, y0 + (over ? tri : 0.0), bx1, y0 + h - (under ? tri : 0.0)};
    colorbar(canvas, bar, ColorMap::diverging(), -row.vmax, row.vmax, row.bar_label);
    const ColorMap cmap = ColorMap::diverging();
    const Stroke edge(colors::black, 0.4);
    if (over) {
      const Vec2 t[3] = {{bx0, bar.y0}, {bx1, bar.y0}, {0.5 * (bx0 + bx1), y0}};
      canvas.polygon(t, cmap(1.0));
      canvas.polyline(t, edge, true);
    }
    if (under) {
      const Vec2 t[3] = {{bx0, bar.y1}, {bx1, bar.y1}, {0.5 * (bx0 + bx1), y0 + h}};
      canvas.polygon(t, cmap(0.0));
      canvas.polyline(t, edge, true);
    }
  }
  if (key_lines) contour_key(canvas, s, kPad + 2.0, W - kPad, maps_y1 + 2.0, true);
  return figure_files(canvas);
}

}  // namespace granudrag::figures
