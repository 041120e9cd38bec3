// Panels, axes, legends, colour bars and the colour wheel (see plot.h).
#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granudrag::render {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(Vec2 p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// Polygon of a non-circular marker with "radius" r (pt) around c.
std::vector<Vec2> marker_shape(MarkerShape s, Vec2 c, double r) {
  std::vector<Vec2> p;
  switch (s) {
    case MarkerShape::square: {
      const double h = r * 0.886;  // same area as the circle
      p = {{c.x - h, c.y - h}, {c.x + h, c.y - h}, {c.x + h, c.y + h}, {c.x - h, c.y + h}};
      break;
    }
    case MarkerShape::diamond: {
      const double h = r * 1.2533;  // same area
      p = {{c.x, c.y - h}, {c.x + h, c.y}, {c.x, c.y + h}, {c.x - h, c.y}};
      break;
    }
    case MarkerShape::triangle_up:
    case MarkerShape::triangle_down: {
      const double R = r * 1.555;  // circumradius of an equilateral triangle of equal area
      const double sgn = s == MarkerShape::triangle_up ? -1.0 : 1.0;  // page y down
      // Centroid at c, shifted down a little so the shape looks centred.
      for (int k = 0; k < 3; ++k) {
        const double a = M_PI / 2.0 + k * 2.0 * M_PI / 3.0;
        p.push_back({c.x + R * std::cos(a), c.y + sgn * R * std::sin(a) - sgn * 0.1 * R});
      }
      break;
    }
    case MarkerShape::pentagon: {
      // Circumradius of a regular pentagon of the circle's area, point up.
      const double R = r * std::sqrt(2.0 * M_PI / (5.0 * std::sin(2.0 * M_PI / 5.0)));
      for (int k = 0; k < 5; ++k) {
        const double a = M_PI / 2.0 + k * 2.0 * M_PI / 5.0;
        p.push_back({c.x + R * std::cos(a), c.y - R * std::sin(a)});
      }
      break;
    }
    case MarkerShape::circle:
      break;
  }
  return p;
}

}  // namespace

void draw_marker(Canvas& cv, Vec2 at, const Marker& m) {
  const double r = 0.5 * m.size;
  if (m.shape == MarkerShape::circle) {
    if (m.filled)
      cv.disk(at, r, m.color);
    else
      cv.disk(at, r, m.open_fill, m.color, m.line_width);
    return;
  }
  if (m.filled) {
    cv.polygon(marker_shape(m.shape, at, r), m.color);
    return;
  }
  // Outline centred half a line width inside the nominal shape.
  const double shrink =
      std::max(0.0, r - 0.5 * m.line_width * (m.shape == MarkerShape::square ? 1.0 : 1.6));
  if (m.open_fill.a > 0.0f) cv.polygon(marker_shape(m.shape, at, r), m.open_fill);
  Stroke s(m.color, m.line_width);
  s.join = Join::miter;
  s.miter_limit = 10.0;
  cv.polyline(marker_shape(m.shape, at, shrink), s, true);
}

Panel::Panel(Canvas& canvas, const Rect& frame) : canvas_(canvas), frame_(frame) {}

Panel& Panel::x_axis(double lo, double hi, Scale s) {
  if (!(hi != lo) || (s == Scale::log && !(lo > 0.0 && hi > 0.0)))
    throw std::invalid_argument("Panel::x_axis: bad range");
  xlo_ = lo;
  xhi_ = hi;
  xs_ = s;
  return *this;
}
Panel& Panel::y_axis(double lo, double hi, Scale s) {
  if (!(hi != lo) || (s == Scale::log && !(lo > 0.0 && hi > 0.0)))
    throw std::invalid_argument("Panel::y_axis: bad range");
  ylo_ = lo;
  yhi_ = hi;
  ys_ = s;
  return *this;
}
Panel& Panel::x_label(std::string m) {
  xlabel_ = std::move(m);
  return *this;
}
Panel& Panel::y_label(std::string m) {
  ylabel_ = std::move(m);
  return *this;
}
Panel& Panel::x_ticks(std::vector<Tick> t) {
  xticks_ = std::move(t);
  return *this;
}
Panel& Panel::y_ticks(std::vector<Tick> t) {
  yticks_ = std::move(t);
  return *this;
}
Panel& Panel::x_tick_target(int n) {
  xtarget_ = n;
  return *this;
}
Panel& Panel::y_tick_target(int n) {
  ytarget_ = n;
  return *this;
}

Panel& Panel::equal_aspect(AspectFit fit, Corner anchor) {
  if (xs_ != Scale::linear || ys_ != Scale::linear)
    throw std::logic_error("Panel::equal_aspect needs linear axes");
  const double dx = std::fabs(xhi_ - xlo_), dy = std::fabs(yhi_ - ylo_);
  const double sx = frame_.width() / dx, sy = frame_.height() / dy;
  if (fit == AspectFit::shrink_frame) {
    const double s = std::min(sx, sy);
    const double w = s * dx, h = s * dy;
    const bool left = anchor == Corner::top_left || anchor == Corner::bottom_left;
    const bool top = anchor == Corner::top_left || anchor == Corner::top_right;
    const double x0 = left ? frame_.x0 : frame_.x1 - w;
    const double y0 = top ? frame_.y0 : frame_.y1 - h;
    frame_ = Rect::from_xywh(x0, y0, w, h);
  } else {
    const double s = std::min(sx, sy);
    // Grow the range of the axis that has room, about its centre.
    if (sx > s + 1e-12) {
      const double half = 0.5 * frame_.width() / s * (xhi_ > xlo_ ? 1.0 : -1.0),
                   c = 0.5 * (xlo_ + xhi_);
      xlo_ = c - half;
      xhi_ = c + half;
    } else if (sy > s + 1e-12) {
      const double half = 0.5 * frame_.height() / s * (yhi_ > ylo_ ? 1.0 : -1.0),
                   c = 0.5 * (ylo_ + yhi_);
      ylo_ = c - half;
      yhi_ = c + half;
    }
  }
  return *this;
}

double Panel::map_x(double x) const {
  double t;
  if (xs_ == Scale::log) {
    if (!(x > 0.0)) return kNaN;
    t = (std::log10(x) - std::log10(xlo_)) / (std::log10(xhi_) - std::log10(xlo_));
  } else {
    t = (x - xlo_) / (xhi_ - xlo_);
  }
  return frame_.x0 + t * frame_.width();
}

double Panel::map_y(double y) const {
  double t;
  if (ys_ == Scale::log) {
    if (!(y > 0.0)) return kNaN;
    t = (std::log10(y) - std::log10(ylo_)) / (std::log10(yhi_) - std::log10(ylo_));
  } else {
    t = (y - ylo_) / (yhi_ - ylo_);
  }
  return frame_.y1 - t * frame_.height();
}

Vec2 Panel::map(double x, double y) const {
  return {map_x(x), map_y(y)};
}
double Panel::x_scale() const {
  return frame_.width() / (xhi_ - xlo_);
}
double Panel::y_scale() const {
  return frame_.height() / (yhi_ - ylo_);
}

std::vector<Tick> Panel::x_tick_list() const {
  if (xticks_) return *xticks_;
  const double lo = std::min(xlo_, xhi_), hi = std::max(xlo_, xhi_);
  return xs_ == Scale::log ? log_ticks(lo, hi) : linear_ticks(lo, hi, xtarget_);
}
std::vector<Tick> Panel::y_tick_list() const {
  if (yticks_) return *yticks_;
  const double lo = std::min(ylo_, yhi_), hi = std::max(ylo_, yhi_);
  return ys_ == Scale::log ? log_ticks(lo, hi) : linear_ticks(lo, hi, ytarget_);
}

void Panel::line(std::span<const double> x, std::span<const double> y, const Stroke& s) {
  if (x.size() != y.size()) throw std::invalid_argument("Panel::line: x and y differ in size");
  canvas_.push_clip(frame_);
  // NaN / non-positive log values break the line into pieces.
  std::vector<Vec2> piece;
  auto flush = [&]() {
    if (piece.size() >= 2) canvas_.polyline(piece, s, false);
    piece.clear();
  };
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec2 p = map(x[i], y[i]);
    if (finite(p))
      piece.push_back(p);
    else
      flush();
  }
  flush();
  canvas_.pop_clip();
}

void Panel::polyline(std::span<const Vec2> pts, const Stroke& s, bool closed) {
  std::vector<Vec2> p;
  p.reserve(pts.size());
  for (const Vec2& q : pts) p.push_back(map(q));
  canvas_.push_clip(frame_);
  canvas_.polyline(p, s, closed);
  canvas_.pop_clip();
}

void Panel::polygon(std::span<const Vec2> pts, Color fill) {
  std::vector<Vec2> p;
  p.reserve(pts.size());
  for (const Vec2& q : pts) p.push_back(map(q));
  canvas_.push_clip(frame_);
  canvas_.polygon(p, fill);
  canvas_.pop_clip();
}

void Panel::markers(std::span<const double> x, std::span<const double> y, const Marker& m) {
  if (x.size() != y.size()) throw std::invalid_argument("Panel::markers: x and y differ in size");
  canvas_.push_clip(frame_);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec2 p = map(x[i], y[i]);
    if (finite(p)) draw_marker(canvas_, p, m);
  }
  canvas_.pop_clip();
}

void Panel::error_bars(std::span<const double> x, std::span<const double> lo,
                       std::span<const double> hi, const ErrorBarStyle& st) {
  if (x.size() != lo.size() || x.size() != hi.size())
    throw std::invalid_argument("Panel::error_bars: sizes differ");
  canvas_.push_clip(frame_);
  Stroke s(st.color, st.width);
  for (std::size_t i = 0; i < x.size(); ++i) {
    Vec2 a = map(x[i], lo[i]), b = map(x[i], hi[i]);
    if (!std::isfinite(a.x)) continue;
    // A log axis with a non-positive lower end: run the bar to the frame.
    if (!std::isfinite(a.y)) a.y = frame_.y1 + 1.0;
    if (!std::isfinite(b.y)) continue;
    canvas_.line(a, b, s);
    if (st.cap > 0.0) {
      const double h = 0.5 * st.cap;
      canvas_.line({a.x - h, a.y}, {a.x + h, a.y}, s);
      canvas_.line({b.x - h, b.y}, {b.x + h, b.y}, s);
    }
  }
  canvas_.pop_clip();
}

void Panel::disks(std::span<const Disk> data) {
  std::vector<Disk> d;
  d.reserve(data.size());
  const double s = std::fabs(x_scale());
  for (const Disk& q : data) {
    Disk p = q;
    p.center = map(q.center);
    p.radius = q.radius * s;
    d.push_back(p);
  }
  canvas_.push_clip(frame_);
  canvas_.disks(d);
  canvas_.pop_clip();
}

void Panel::segments(std::span<const Segment> data, Cap cap) {
  std::vector<Segment> d;
  d.reserve(data.size());
  for (const Segment& q : data) d.push_back({map(q.a), map(q.b), q.width, q.color});
  canvas_.push_clip(frame_);
  canvas_.segments(d, cap);
  canvas_.pop_clip();
}

void Panel::arrow(Vec2 tail, Vec2 head, const ArrowStyle& st) {
  canvas_.push_clip(frame_);
  canvas_.arrow(map(tail), map(head), st);
  canvas_.pop_clip();
}

void Panel::field(const ScalarField& f, const ColorMap& cmap, double vmin, double vmax) {
  if (f.nx < 1 || f.ny < 1 || f.values.size() != std::size_t(f.nx) * std::size_t(f.ny))
    throw std::invalid_argument("Panel::field: bad field");
  // Shared cell edges (page coordinates) so neighbouring cells meet exactly.
  std::vector<double> ex(std::size_t(f.nx) + 1), ey(std::size_t(f.ny) + 1);
  const double dx = f.nx > 1 ? f.dx() : (f.x1 - f.x0), dy = f.ny > 1 ? f.dy() : (f.y1 - f.y0);
  for (int i = 0; i <= f.nx; ++i) ex[std::size_t(i)] = map_x(f.x0 + (i - 0.5) * dx);
  for (int j = 0; j <= f.ny; ++j) ey[std::size_t(j)] = map_y(f.y0 + (j - 0.5) * dy);
  std::vector<Color> cols(f.values.size(), colors::transparent);
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) {
      const double v = f.at(i, j);
      if (std::isfinite(v))
        cols[std::size_t(j) * std::size_t(f.nx) + std::size_t(i)] = cmap.map(v, vmin, vmax);
    }
  }
  canvas_.push_clip(frame_);
  canvas_.cells(ex, ey, cols);
  canvas_.pop_clip();
}

void Panel::contours(const ScalarField& f, double level, const Stroke& s) {
  canvas_.push_clip(frame_);
  for (const Polyline& pl : marching_squares(f, level)) {
    std::vector<Vec2> p;
    p.reserve(pl.points.size());
    for (const Vec2& q : pl.points) p.push_back(map(q));
    canvas_.polyline(p, s, pl.closed);
  }
  canvas_.pop_clip();
}

Rect Panel::text(Vec2 data, std::string_view markup, const TextStyle& st) {
  return canvas_.text(map(data), markup, st);
}

Rect Panel::draw_axes(const AxesStyle& st) {
  return layout_axes(st, true);
}

Rect Panel::axes_box(const AxesStyle& st) const {
  return const_cast<Panel*>(this)->layout_axes(st, false);
}

Panel& Panel::fit_into(const Rect& area, const AxesStyle& st) {
  frame_ = area;
  // Margins barely depend on the frame size (only through which ticks
  // exist), so two passes settle them.
  for (int pass = 0; pass < 2; ++pass) {
    const Rect box = axes_box(st);
    const double l = frame_.x0 - box.x0, t = frame_.y0 - box.y0, r = box.x1 - frame_.x1,
                 b = box.y1 - frame_.y1;
    frame_ = {area.x0 + l, area.y0 + t, area.x1 - r, area.y1 - b};
    if (frame_.is_empty()) throw std::runtime_error("Panel::fit_into: area too small for the axes");
  }
  return *this;
}

Rect Panel::layout_axes(const AxesStyle& st, bool draw) {
  Canvas& cv = canvas_;
  auto text = [&](Vec2 at, std::string_view m, const TextStyle& ts) {
    return draw ? cv.text(at, m, ts) : cv.text_box(at, m, ts);
  };
  auto line = [&](Vec2 a, Vec2 b, const Stroke& s) {
    if (draw) cv.line(a, b, s);
  };
  Rect box = frame_;
  const double dir = st.ticks_inward ? -1.0 : 1.0;  // along the outward normal
  Stroke tick(st.color, st.tick_width);
  const auto xt = x_tick_list(), yt = y_tick_list();
  const double xmin = std::min(map_x(xlo_), map_x(xhi_)), xmax = std::max(map_x(xlo_), map_x(xhi_));
  const double eps = 1e-6;
  // x ticks (bottom, top).
  double x_label_top = frame_.y1;
  for (const Tick& t : xt) {
    const double X = map_x(t.value);
    if (!std::isfinite(X) || X < xmin - eps || X > xmax + eps) continue;
    const double len = t.major ? st.major_length : st.minor_length;
    line({X, frame_.y1}, {X, frame_.y1 + dir * len}, tick);
    if (st.mirror_ticks) line({X, frame_.y0}, {X, frame_.y0 - dir * len}, tick);
    if (!st.ticks_inward) {
      box.include(Vec2{X, frame_.y1 + len});
      if (st.mirror_ticks) box.include(Vec2{X, frame_.y0 - len});
    }
  }
  const double xl_y = frame_.y1 + (st.ticks_inward ? 0.0 : st.major_length) + st.tick_pad;
  if (st.x_tick_labels) {
    TextStyle ts;
    ts.font = st.tick_font;
    ts.color = st.color;
    ts.halign = HAlign::center;
    ts.valign = VAlign::top;
    for (const Tick& t : xt) {
      if (t.label.empty()) continue;
      const double X = map_x(t.value);
      if (!std::isfinite(X) || X < xmin - eps || X > xmax + eps) continue;
      const Rect r = text({X, xl_y}, t.label, ts);
      box.include(r);
      x_label_top = std::max(x_label_top, r.y1);
    }
  }
  // y ticks (left, right).
  const double ymin = std::min(map_y(ylo_), map_y(yhi_)), ymax = std::max(map_y(ylo_), map_y(yhi_));
  double y_label_right = frame_.x0;
  for (const Tick& t : yt) {
    const double Y = map_y(t.value);
    if (!std::isfinite(Y) || Y < ymin - eps || Y > ymax + eps) continue;
    const double len = t.major ? st.major_length : st.minor_length;
    line({frame_.x0, Y}, {frame_.x0 - dir * len, Y}, tick);
    if (st.mirror_ticks) line({frame_.x1, Y}, {frame_.x1 + dir * len, Y}, tick);
    if (!st.ticks_inward) {
      box.include(Vec2{frame_.x0 - len, Y});
      if (st.mirror_ticks) box.include(Vec2{frame_.x1 + len, Y});
    }
  }
  const double yl_x = frame_.x0 - (st.ticks_inward ? 0.0 : st.major_length) - st.tick_pad;
  if (st.y_tick_labels) {
    TextStyle ts;
    ts.font = st.tick_font;
    ts.color = st.color;
    ts.halign = HAlign::right;
    ts.valign = VAlign::middle;
    for (const Tick& t : yt) {
      if (t.label.empty()) continue;
      const double Y = map_y(t.value);
      if (!std::isfinite(Y) || Y < ymin - eps || Y > ymax + eps) continue;
      const Rect r = text({yl_x, Y}, t.label, ts);
      box.include(r);
      y_label_right = std::min(y_label_right, r.x0);
    }
  }
  Stroke frame(st.color, st.frame_width);
  frame.join = Join::miter;
  if (draw) cv.stroke_rect(frame_, frame);
  box.include(frame_.inset(-0.5 * st.frame_width));
  if (!xlabel_.empty()) {
    TextStyle ts;
    ts.font = st.label_font;
    ts.color = st.color;
    ts.halign = HAlign::center;
    ts.valign = VAlign::top;
    const double top = std::max(x_label_top, xl_y) + st.label_pad;
    box.include(text({frame_.center().x, top}, xlabel_, ts));
  }
  if (!ylabel_.empty()) {
    TextStyle ts;
    ts.font = st.label_font;
    ts.color = st.color;
    ts.halign = HAlign::center;
    ts.valign = VAlign::bottom;
    ts.angle_deg = 90.0;
    const double right = std::min(y_label_right, yl_x) - st.label_pad;
    box.include(text({right, frame_.center().y}, ylabel_, ts));
  }
  return box;
}

Rect Panel::tag(std::string_view markup, Corner c, const Font& font, double pad, Color color) {
  TextStyle ts;
  ts.font = font;
  ts.color = color;
  const bool left = c == Corner::top_left || c == Corner::bottom_left;
  const bool top = c == Corner::top_left || c == Corner::top_right;
  ts.halign = left ? HAlign::left : HAlign::right;
  ts.valign = top ? VAlign::top : VAlign::bottom;
  const Vec2 at{left ? frame_.x0 + pad : frame_.x1 - pad, top ? frame_.y0 + pad : frame_.y1 - pad};
  return canvas_.text(at, markup, ts);
}

Rect Panel::legend(const std::vector<LegendEntry>& entries, Corner c, const LegendStyle& st) {
  if (entries.empty()) return Rect::empty();
  // Measure rows.
  std::vector<TextMetrics> m;
  double text_w = 0.0;
  double sample_w = 0.0;
  for (const LegendEntry& e : entries) {
    m.push_back(canvas_.measure(e.label, st.font));
    text_w = std::max(text_w, m.back().advance);
    if (e.line) sample_w = std::max(sample_w, st.sample_length);
    if (e.marker) sample_w = std::max(sample_w, e.marker->size);
  }
  const double gap = 0.35 * st.font.size_pt;
  std::vector<double> row_h;
  double total_h = 0.0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    double h = m[i].ascent + m[i].descent;
    if (entries[i].marker) h = std::max(h, entries[i].marker->size);
    row_h.push_back(h);
    total_h += h + (i ? st.row_gap : 0.0);
  }
  const double w = st.padding * 2.0 + sample_w + gap + text_w;
  const double hgt = st.padding * 2.0 + total_h;
  const bool left = c == Corner::top_left || c == Corner::bottom_left;
  const bool top = c == Corner::top_left || c == Corner::top_right;
  const double margin = st.box ? st.padding : 0.0;
  const double x0 = left ? frame_.x0 + margin : frame_.x1 - margin - w;
  const double y0 = top ? frame_.y0 + margin : frame_.y1 - margin - hgt;
  const Rect r = Rect::from_xywh(x0, y0, w, hgt);
  if (st.box) {
    canvas_.fill_rect(r, st.box_fill);
    canvas_.stroke_rect(r, st.box_stroke);
  }
  double y = y0 + st.padding;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = y + 0.5 * row_h[i];
    const double sx = x0 + st.padding;
    if (e.line) canvas_.line({sx, cy}, {sx + sample_w, cy}, *e.line);
    if (e.marker) draw_marker(canvas_, {sx + 0.5 * sample_w, cy}, *e.marker);
    TextStyle ts;
    ts.font = st.font;
    ts.valign = VAlign::middle;
    canvas_.text({sx + sample_w + gap, cy}, e.label, ts);
    y += row_h[i] + st.row_gap;
  }
  return r;
}

Rect colorbar(Canvas& cv, const Rect& bar, const ColorMap& cmap, double vmin, double vmax,
              std::string_view label, const AxesStyle& st, bool vertical,
              std::optional<std::vector<Tick>> ticks) {
  // Gradient: one cell per table entry.
  const int n = ColorMap::kSize;
  std::vector<double> along(std::size_t(n) + 1);
  std::vector<Color> cols(static_cast<std::size_t>(n));
  for (int k = 0; k <= n; ++k) {
    const double t = double(k) / n;
    along[std::size_t(k)] = vertical ? bar.y1 - t * bar.height() : bar.x0 + t * bar.width();
  }
  for (int k = 0; k < n; ++k) cols[std::size_t(k)] = cmap((k + 0.5) / n);
  const double across_x[2] = {bar.x0, bar.x1}, across_y[2] = {bar.y0, bar.y1};
  if (vertical)
    cv.cells(across_x, along, cols);
  else
    cv.cells(along, across_y, cols);
  Rect box = bar;
  const std::vector<Tick> tl =
      ticks ? *ticks : linear_ticks(std::min(vmin, vmax), std::max(vmin, vmax), 4);
  Stroke tick(st.color, st.tick_width);
  TextStyle ts;
  ts.font = st.tick_font;
  ts.color = st.color;
  double outer = vertical ? bar.x1 : bar.y1;
  for (const Tick& t : tl) {
    const double u = (t.value - vmin) / (vmax - vmin);
    if (u < -1e-9 || u > 1.0 + 1e-9) continue;
    const double len = t.major ? st.major_length * 0.7 : st.minor_length * 0.7;
    if (vertical) {
      const double Y = bar.y1 - u * bar.height();
      cv.line({bar.x1, Y}, {bar.x1 - len, Y}, tick);
      cv.line({bar.x0, Y}, {bar.x0 + len, Y}, tick);
      if (!t.label.empty()) {
        ts.halign = HAlign::left;
        ts.valign = VAlign::middle;
        const Rect r = cv.text({bar.x1 + st.tick_pad, Y}, t.label, ts);
        box.include(r);
        outer = std::max(outer, r.x1);
      }
    } else {
      const double X = bar.x0 + u * bar.width();
      cv.line({X, bar.y1}, {X, bar.y1 - len}, tick);
      cv.line({X, bar.y0}, {X, bar.y0 + len}, tick);
      if (!t.label.empty()) {
        ts.halign = HAlign::center;
        ts.valign = VAlign::top;
        const Rect r = cv.text({X, bar.y1 + st.tick_pad}, t.label, ts);
        box.include(r);
        outer = std::max(outer, r.y1);
      }
    }
  }
  Stroke frame(st.color, st.frame_width * 0.8);
  cv.stroke_rect(bar, frame);
  if (!label.empty()) {
    TextStyle ls;
    ls.font = st.label_font;
    ls.color = st.color;
    ls.halign = HAlign::center;
    if (vertical) {
      ls.valign = VAlign::top;
      ls.angle_deg = 90.0;
      box.include(cv.text({outer + st.label_pad, bar.center().y}, label, ls));
    } else {
      ls.valign = VAlign::top;
      box.include(cv.text({bar.center().x, outer + st.label_pad}, label, ls));
    }
  }
  return box;
}

Rect color_wheel(Canvas& cv, Vec2 c, double radius, double hole_fraction, bool axis_labels,
                 const Font& font) {
  const int n = 180;
  const double r0 = radius * std::clamp(hole_fraction, 0.0, 0.95), r1 = radius;
  std::vector<Vec2> pts;
  std::vector<Color> cols;
  auto at = [&](double r, double th) {
    return Vec2{c.x + r * std::cos(th), c.y - r * std::sin(th)};
  };
  for (int k = 0; k < n; ++k) {
    const double a0 = 2.0 * M_PI * k / n, a1 = 2.0 * M_PI * (k + 1) / n;
    const Color c0 = angle_color(a0), c1 = angle_color(a1);
    const Vec2 p00 = at(r0, a0), p10 = at(r1, a0), p01 = at(r0, a1), p11 = at(r1, a1);
    for (auto [p, col] :
         {std::pair{p00, c0}, {p10, c0}, {p11, c1}, {p00, c0}, {p11, c1}, {p01, c1}}) {
      pts.push_back(p);
      cols.push_back(col);
    }
  }
  cv.triangles(pts, cols);
  Stroke s(colors::black, 0.4);
  std::vector<Vec2> outer, inner;
  for (int k = 0; k < 256; ++k) {
    const double a = 2.0 * M_PI * k / 256;
    outer.push_back(at(r1, a));
    inner.push_back(at(r0, a));
  }
  cv.polyline(outer, s, true);
  if (r0 > 0.0) cv.polyline(inner, s, true);
  Rect box{c.x - r1, c.y - r1, c.x + r1, c.y + r1};
  if (axis_labels) {
    // Arrows of the x and y directions through the hole, labelled.
    ArrowStyle as;
    as.width = 0.5;
    as.head_length = 0.25 * r0 + 1.0;
    as.head_width = 0.2 * r0 + 0.8;
    const double l = std::max(r0 * 0.8, 2.0);
    cv.arrow({c.x - l, c.y}, {c.x + l, c.y}, as);
    cv.arrow({c.x, c.y + l}, {c.x, c.y - l}, as);
    TextStyle ts;
    ts.font = font;
    ts.halign = HAlign::left;
    ts.valign = VAlign::middle;
    box.include(cv.text({c.x + r1 + 1.5, c.y}, "x", ts));
    ts.halign = HAlign::center;
    ts.valign = VAlign::bottom;
    box.include(cv.text({c.x, c.y - r1 - 1.5}, "y", ts));
  }
  return box;
}

std::vector<Rect> grid_frames(const Rect& area, int rows, int cols, double hgap, double vgap) {
  if (rows < 1 || cols < 1) throw std::invalid_argument("grid_frames: rows and cols must be >= 1");
  const double w = (area.width() - hgap * (cols - 1)) / cols;
  const double h = (area.height() - vgap * (rows - 1)) / rows;
  std::vector<Rect> out;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      out.push_back(Rect::from_xywh(area.x0 + c * (w + hgap), area.y0 + r * (h + vgap), w, h));
  return out;
}

}  // namespace granudrag::render
