#include "figures/fv.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace granudrag::figures {

using namespace render;

FvData collect_fv(const pipeline::StageContext& ctx, const std::vector<SweepPoint>& inputs,
                  const FvDefaults& defaults, const std::function<Marker(int, int)>& style) {
  // Series order: two intruders at the base phi by Delta, then the other
  // phis, then three intruders, then one.
  struct Key {
    int order;  // 0: two intruders, 1: three, 2: one
    bool other_phi;
    double phi, delta;
    auto tie() const { return std::tie(order, other_phi, phi, delta); }
    bool operator<(const Key& o) const { return tie() < o.tie(); }
  };
  std::map<Key, std::vector<FvPoint>> groups;
  std::map<std::tuple<Key, double>, bool> seen;
  for (const auto& in : inputs) {
    ParsedPoint p = point_of(ctx, in.name);
    FvPoint pt;
    pt.n_intruder = static_cast<int>(p.get("scene.N_intruder", defaults.n_intruder));
    pt.delta = pt.n_intruder > 1 ? p.get("scene.Delta", defaults.delta) : std::nan("");
    pt.phi = p.get("scene.phi", defaults.phi);
    const io::ArtifactData& s = ctx.input(in.name);
    pt.force = s.scalar("F_drag");
    pt.v = s.scalar("V");
    pt.v_error = s.scalar("V_error");
    pt.state = state_code(s);
    pt.steady = s.has_attribute("quality") && s.attribute("quality") == "steady";
    pt.reached_max_time =
        s.has_attribute("stop_reason") && s.attribute("stop_reason") == "max_time";
    Key k{pt.n_intruder == 2   ? 0
          : pt.n_intruder == 3 ? 1
                               : 2,
          pt.phi != defaults.phi, pt.phi, pt.n_intruder > 1 ? pt.delta : 0.0};
    if (!seen.emplace(std::make_tuple(k, pt.force), true).second) continue;
    groups[k].push_back(pt);
  }
  FvData out;
  int index = 0;
  for (auto& [k, pts] : groups) {
    std::sort(pts.begin(), pts.end(),
              [](const FvPoint& a, const FvPoint& b) { return a.force < b.force; });
    const int n = pts.front().n_intruder;
    std::string label;
    if (n == 1) {
      label = "one intruder";
    } else {
      label = std::string(n == 3 ? "three, " : "") + "\\Delta = " + number_text(k.delta) + "d";
      if (k.phi != defaults.phi) label += ", \\varphi = " + number_text(k.phi);
    }
    out.series.push_back({label, style(index, n), n, pts.front().delta, pts.front().phi});
    for (auto& p : pts) {
      p.series = index;
      out.points.push_back(p);
    }
    ++index;
  }
  return out;
}

Marker fv_series_marker(int n_intruder, double delta, double phi, const FvDefaults& defaults) {
  Marker m;
  m.filled = false;
  m.size = 4.2;
  m.line_width = 0.7;
  if (n_intruder == 1) {
    m.color = colors::black;
    m.shape = MarkerShape::circle;
    return m;
  }
  if (n_intruder == 3) {
    m.color = colors::red;
    m.shape = MarkerShape::square;
    return m;
  }
  if (phi == defaults.phi) {
    struct Style {
      double delta;
      MarkerShape shape;
      Color color;
    };
    static const Style by_delta[] = {{12.0, MarkerShape::square, colors::blue},
                                     {15.0, MarkerShape::circle, colors::red},
                                     {20.0, MarkerShape::triangle_up, colors::green},
                                     {30.0, MarkerShape::diamond, colors::orange}};
    m.shape = MarkerShape::triangle_down;
    m.color = colors::purple;
    for (const auto& s : by_delta)
      if (s.delta == delta) {
        m.shape = s.shape;
        m.color = s.color;
      }
    return m;
  }
  if (phi == 0.78) {
    m.shape = MarkerShape::triangle_down;
    m.color = colors::purple;
  } else if (phi == 0.82) {
    m.shape = MarkerShape::pentagon;
    m.color = colors::sky;
  } else {
    m.shape = MarkerShape::diamond;
    m.color = colors::black;
  }
  return m;
}

FvData fv_subset(const FvData& data, const std::function<bool(const FvSeries&)>& keep) {
  FvData out;
  std::vector<int> index(data.series.size(), -1);
  for (std::size_t s = 0; s < data.series.size(); ++s)
    if (keep(data.series[s])) {
      index[s] = int(out.series.size());
      out.series.push_back(data.series[s]);
    }
  for (FvPoint p : data.points)
    if (p.series >= 0 && std::size_t(p.series) < index.size() &&
        index[std::size_t(p.series)] >= 0) {
      p.series = index[std::size_t(p.series)];
      out.points.push_back(p);
    }
  return out;
}

Table fv_table(const FvData& data) {
  Table t;
  t.add("series", "1", "series index (legend order)");
  t.add("N_intruder", "1", "number of intruders");
  t.add("Delta", "d", "intruder spacing (NaN for one intruder)");
  t.add("phi", "1", "packing fraction");
  t.add("F_drag", "k_n d", "drag force on each intruder, F*_drag");
  t.add("V", "d/sqrt(m/k_n)", "steady speed V* as measured");
  t.add("V_error", "d/sqrt(m/k_n)", "standard error of V (error bar +-1)");
  t.add_coded("state", "steady state of the run", {"stuck", "creeping", "moving"});
  t.add("stuck", "1", "1 if stuck (drawn filled at V* = 0)");
  t.add("V_plotted", "d/sqrt(m/k_n)", "V* as drawn (0 for stuck runs)");
  t.add("steady", "1", "1 if the steady stage's quality is steady (stationary and converged)");
  t.add("max_time", "1", "1 if the drag run ended on drag.max_time rather than its stop rule");
  for (const auto& p : data.points)
    t.row({double(p.series), double(p.n_intruder), p.delta, p.phi, p.force, p.v, p.v_error,
           double(p.state), p.state == 0 ? 1.0 : 0.0, p.state == 0 ? 0.0 : p.v,
           p.steady ? 1.0 : 0.0, p.reached_max_time ? 1.0 : 0.0});
  return t;
}

double DragLaw::mass() const {
  return mean_mass ? 0.5 * (1.0 + size_ratio * size_ratio) : 1.0;
}

double DragLaw::coefficient() const {
  const double m = mass();
  const double M = intruder_density * D * D;
  const double d = 1.0;
  return 2.0 / M_PI * phi * (M * m / (M + m)) * (D + d) / (d * d) *
         (14.0 / 9.0 + 4.0 / 3.0 * e_n + 2.0 / 9.0 * e_t);
}

FvCurve drag_law_curve(const DragLaw& law, double F_Y, double f_max, int n) {
  FvCurve c;
  const double k = law.coefficient();
  if (!(f_max > F_Y)) return c;
  for (int i = 0; i < n; ++i) {
    // Denser near F_Y where the square root is steep.
    const double u = double(i) / (n - 1);
    const double F = F_Y + (f_max - F_Y) * u * u;
    c.F.push_back(F);
    c.V.push_back(std::sqrt((F - F_Y) / k));
  }
  return c;
}

namespace {

double nice_ceiling(double v) {
  if (!(v > 0)) return 1.0;
  const double step = nice_step(0.0, v, 5);
  return std::ceil(v / step - 1e-9) * step;
}

}  // namespace

std::pair<double, double> fv_force_range(double f_min, double f_max) {
  const double span = std::max(f_max - f_min, 0.1 * f_max);
  const double step = nice_step(f_min - 0.1 * span, f_max + 0.1 * span, 5);
  const double lo = std::floor((f_min - 0.1 * span) / step + 1e-9) * step;
  const double hi = std::ceil((f_max + 0.1 * span) / step - 1e-9) * step;
  return {std::max(lo, 0.0), hi};
}

std::string fv_phi_text(double phi) {
  char t[32];
  std::snprintf(t, sizeof t, "%.2f", phi);
  return t;
}

FvAxes fv_axes_for(const std::vector<const FvData*>& panels, const std::optional<FvCurve>& curve) {
  double f_max = 0.0, f_min = INFINITY, v_max = 0.0;
  for (const FvData* d : panels)
    for (const auto& p : d->points) {
      f_max = std::max(f_max, p.force);
      f_min = std::min(f_min, p.force);
      if (p.state != 0) v_max = std::max(v_max, p.v + p.v_error);
    }
  if (curve)
    for (std::size_t i = 0; i < curve->F.size(); ++i)
      if (curve->F[i] <= f_max * 1.05) v_max = std::max(v_max, curve->V[i]);
  FvAxes a;
  if (!(f_max > 0) || !std::isfinite(f_min)) return a;
  std::tie(a.f_lo, a.f_hi) = fv_force_range(f_min, f_max);
  a.v_hi = v_max > 0 ? nice_ceiling(v_max * 1.08) : 0.01;
  return a;
}

PlotFrame draw_fv(Canvas& canvas, const Rect& area, const FvData& data,
                  const std::optional<FvCurve>& curve, const FvAxes& axes) {
  const bool log_axes = axes.log;
  double f_max = 0.0, f_min = INFINITY, v_max = 0.0, v_min_pos = INFINITY;
  for (const auto& p : data.points) {
    f_max = std::max(f_max, p.force);
    f_min = std::min(f_min, p.force);
    if (p.state != 0) {
      v_max = std::max(v_max, p.v + p.v_error);
      if (p.v - p.v_error > 0)
        v_min_pos = std::min(v_min_pos, p.v - p.v_error);
      else if (p.v > 0)
        v_min_pos = std::min(v_min_pos, p.v);
    }
  }
  if (curve)
    for (std::size_t i = 0; i < curve->F.size(); ++i)
      if (curve->F[i] <= f_max * 1.05) v_max = std::max(v_max, curve->V[i]);
  if (!(f_max > 0)) f_max = 0.05;
  if (!(v_max > 0)) v_max = 0.01;

  // A tag takes a strip above the panel.
  Rect panel_area = area;
  if (!axes.tag.empty()) {
    const Rect box =
        canvas.text({area.x0, area.y0}, axes.tag, TextStyle(8.0, HAlign::left, VAlign::top));
    if (!axes.subtitle.empty())
      canvas.text({box.x1 + 6.0, box.y1}, axes.subtitle,
                  TextStyle(6.5, HAlign::left, VAlign::bottom));
    panel_area.y0 += 10.0;
  }
  Panel p(canvas, panel_area);
  double x_lo, x_hi, y_lo, y_hi;
  if (log_axes) {
    x_lo = std::pow(10.0, std::floor(std::log10(f_min / 1.1) * 4) / 4);
    x_hi = std::pow(10.0, std::ceil(std::log10(f_max * 1.1) * 4) / 4);
    if (!std::isfinite(v_min_pos)) v_min_pos = v_max / 100;
    y_lo = std::pow(10.0, std::floor(std::log10(v_min_pos / 1.5)));
    y_hi = std::pow(10.0, std::ceil(std::log10(v_max * 1.3) * 2) / 2);
    p.x_axis(x_lo, x_hi, Scale::log).y_axis(y_lo, y_hi, Scale::log);
  } else {
    const FvAxes fallback = fv_axes_for({&data}, curve);
    x_lo = std::isfinite(axes.f_lo) ? axes.f_lo : fallback.f_lo;
    x_hi = std::isfinite(axes.f_hi) ? axes.f_hi : fallback.f_hi;
    if (!(x_hi > x_lo)) {
      x_lo = 0.0;
      x_hi = nice_ceiling(f_max * 1.04);
    }
    y_hi = std::isfinite(axes.v_hi) ? axes.v_hi : nice_ceiling(v_max * 1.08);
    y_lo = -0.04 * y_hi;
    p.x_axis(x_lo, x_hi).y_axis(y_lo, y_hi);
  }
  p.x_label("F^*_{drag}").y_label("V^*");
  p.fit_into(panel_area);

  if (curve && !curve->F.empty()) {
    std::vector<double> cf, cv;
    for (std::size_t i = 0; i < curve->F.size(); ++i) {
      if (log_axes && !(curve->V[i] > 0)) continue;
      cf.push_back(curve->F[i]);
      cv.push_back(curve->V[i]);
    }
    p.line(cf, cv, Stroke(colors::black, 0.8));
  }
  if (!log_axes) {
    const double zx[2] = {x_lo, x_hi}, zy[2] = {0.0, 0.0};
    p.line(zx, zy, Stroke(colors::light_gray, 0.4));
  }

  // Stuck points of several series at one force would hide each other at
  // V* = 0: they are spread horizontally, in series order, by 0.7% of the
  // axis (a factor 1.012 on log axes). The table keeps the true forces.
  std::map<double, std::vector<int>> stuck_at;  // force -> series stuck there
  for (const auto& pt : data.points)
    if (pt.state == 0 || (log_axes && !(pt.v > 0))) {
      auto& v = stuck_at[pt.force];
      if (std::find(v.begin(), v.end(), pt.series) == v.end()) v.push_back(pt.series);
    }
  for (auto& [f, v] : stuck_at) std::sort(v.begin(), v.end());
  auto dodged = [&](double force, int series) {
    const auto& v = stuck_at[force];
    const auto k = std::find(v.begin(), v.end(), series) - v.begin();
    const double shift = double(k) - 0.5 * double(v.size() - 1);
    return log_axes ? force * std::pow(1.012, shift) : force + shift * 0.007 * (x_hi - x_lo);
  };

  bool any_stuck = false, any_unsteady = false;
  for (std::size_t s = 0; s < data.series.size(); ++s) {
    const Marker& m = data.series[s].marker;
    std::vector<double> fx, vy, lo, hi, sx, sy, ux, uy;
    for (const auto& pt : data.points) {
      if (pt.series != int(s)) continue;
      if (pt.state == 0 || (log_axes && !(pt.v > 0))) {
        sx.push_back(dodged(pt.force, pt.series));
        sy.push_back(log_axes ? y_lo : 0.0);
        any_stuck = any_stuck || pt.state == 0;
        continue;
      }
      fx.push_back(pt.force);
      vy.push_back(pt.v);
      if (!pt.steady) {  // moving without a steady V: a dot in the marker
        ux.push_back(pt.force);
        uy.push_back(pt.v);
        any_unsteady = true;
      }
      double l = pt.v - pt.v_error, h = pt.v + pt.v_error;
      if (log_axes && !(l > y_lo)) l = y_lo;
      lo.push_back(l);
      hi.push_back(h);
    }
    ErrorBarStyle eb;
    eb.color = m.color;
    eb.cap = 0.0;
    p.error_bars(fx, lo, hi, eb);
    p.markers(fx, vy, m);
    Marker dot = m;
    dot.shape = MarkerShape::circle;
    dot.filled = true;
    dot.size = 0.4 * m.size;
    p.markers(ux, uy, dot);
    Marker filled = m;
    filled.filled = true;
    if (log_axes) filled.shape = MarkerShape::triangle_down;
    p.markers(sx, sy, filled);
  }
  p.draw_axes();

  std::vector<LegendEntry> legend;
  for (const auto& s : data.series) legend.push_back({s.label, s.marker, std::nullopt});
  if (any_stuck && axes.state_keys) {
    Marker m;
    m.color = colors::gray;
    m.filled = true;
    if (log_axes) m.shape = MarkerShape::triangle_down;
    legend.push_back({log_axes ? "stuck (V^* = 0)" : "filled: stuck, at V^* = 0", m, std::nullopt});
  }
  if (any_unsteady && axes.state_keys) {
    Marker m;
    m.color = colors::gray;
    m.filled = true;
    m.size = 1.8;
    legend.push_back({"dot inside: no steady V", m, std::nullopt});
  }
  if (curve && !curve->F.empty()) {
    legend.push_back({curve->label, std::nullopt, Stroke(colors::black, 0.8)});
    for (const auto& n : curve->notes) legend.push_back({n, std::nullopt, std::nullopt});
  }
  for (const auto& n : axes.notes) legend.push_back({n, std::nullopt, std::nullopt});
  p.legend(legend, Corner::top_left);
  return PlotFrame::of(p, canvas, log_axes, log_axes);
}

}  // namespace granudrag::figures
