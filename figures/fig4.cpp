// Fig. 4: yield force F_Y against the bottom friction mu_b, with the paper's
// dashed line F_Y = 9.2e2 mu_b m g and our own proportional fit, in two
// panels: (a) F_Y itself, as the paper draws it; (b) the ratio
// F_Y/(mu_b m g), where the stuck-to-moving brackets (a few per cent, hidden
// under the markers in (a)) and any drift of the ratio with mu_b are seen,
// beside the paper's 9.2e2 and the fit's slope.
//
// Inputs: every `yield` point of fig4_yield and, when the config has it,
// yield_seeds (the same search over packings), drawn in (b) as small grey
// points beside the mu_b it was made at: the spread the packing alone gives.
// Each point is the bracket midpoint with the bracket [F_lo, F_hi] as its
// bar. A search that did not close its bracket is drawn by what it bounds:
// stuck even at the largest force -> an up triangle at F_lo (F_Y > F_lo);
// moving at the smallest -> a down triangle at F_hi. m is the small-disk mass
// (the unit); g is stated at the top of the figure.
#include <algorithm>
#include <cmath>
#include <set>

#include "figures/figure_stage.h"
#include "figures/figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

constexpr double kPaperSlope = 9.2e2;  // F_Y / (mu_b m g), paper Sec. 3.1 and Fig. 4

int status_code(const std::string& s) {
  if (s == "done") return 0;
  if (s == "probe limit") return 1;
  if (s == "non-monotone") return 2;
  if (s == "above maximum force") return 3;
  if (s == "below minimum force") return 4;
  return 5;
}

class Fig4Stage final : public FigureStage {
 public:
  std::string name() const override { return "fig4"; }
  int version() const override { return 8; }
  std::string description() const override {
    return "Fig. 4: yield force F_Y against mu_b with F_Y = 9.2e2 mu_b m g";
  }
  std::vector<std::string> upstream() const override { return {"yield"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (const auto& p : experiment_points(config, {"fig4_yield", "yield_seeds"}, "yield"))
      out.push_back({p.name, "yield", p.overrides});
    return out;
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    struct Row {
      double mu_b, g, F_Y, F_lo, F_hi;
      int status;
      double probes;
      double seed = 0;
    };
    std::vector<Row> rows, spread;
    const double base_seed = double(ctx.integer("pack.seed"));
    std::set<double> deltas;  // the spacing of the searches, for the figure's header
    for (const auto& n : input_names(ctx)) {
      ParsedPoint p = point_of(ctx, n);
      const io::ArtifactData& y = ctx.input(n);
      // A packing search on the base seed is the fig4 point itself.
      if (p.experiment == "yield_seeds" && p.get("pack.seed", base_seed) == base_seed) continue;
      deltas.insert(p.get("scene.Delta", ctx.real("scene.Delta")));
      (p.experiment == "yield_seeds" ? spread : rows)
          .push_back({p.get("bottom.mu_b", ctx.real("bottom.mu_b")),
                      p.get("bottom.g", ctx.real("bottom.g")), y.scalar("F_Y"), y.scalar("F_lo"),
                      y.scalar("F_hi"), status_code(y.attribute("status")),
                      double(y.f64("probe_force").size()), p.get("pack.seed", base_seed)});
    }
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.mu_b < b.mu_b; });

    FigureOutput out;
    Table& t = out.table;
    t.add("mu_b", "1", "bottom friction coefficient");
    t.add("F_Y", "k_n d", "yield force F*_Y, midpoint of the bracket (NaN if not bracketed)");
    t.add("F_lo", "k_n d", "largest force at which the intruders were stuck");
    t.add("F_hi", "k_n d", "smallest force at which they moved");
    t.add("F_Y_over_mu_b_m_g", "1", "F_Y / (mu_b m g), m the small-disk mass");
    t.add_coded("status", "outcome of the yield search",
                {"done", "probe_limit", "non_monotone", "stuck_at_every_force",
                 "moving_at_every_force", "other"});
    t.add("probes", "1", "drag runs used by the search");
    t.add("g", "k_n d/m", "gravitational acceleration");
    t.add("pack_seed", "1", "packing of the search");
    t.add("spread", "1",
          "1: the same search on another packing (yield_seeds, grey in b; not in the fit)");
    for (const auto* set : {&rows, &spread})
      for (const auto& r : *set)
        t.row({r.mu_b, r.F_Y, r.F_lo, r.F_hi, r.F_Y / (r.mu_b * 1.0 * r.g), double(r.status),
               r.probes, r.g, r.seed, set == &spread ? 1.0 : 0.0});

    // Proportional fit through the origin over the bracketed points.
    double sxy = 0.0, sxx = 0.0;
    for (const auto& r : rows)
      if (std::isfinite(r.F_Y) && r.mu_b > 0) {
        const double x = r.mu_b * r.g;
        sxy += x * r.F_Y;
        sxx += x * x;
      }
    const double slope = sxx > 0 ? sxy / sxx : std::nan("");
    out.extra.put_scalar("fit_slope", slope, "1",
                         "least-squares F_Y / (mu_b m g) through the origin (bracketed points)");
    out.extra.put_scalar("paper_slope", kPaperSlope, "1", "the paper's F_Y / (mu_b m g)");

    const double g = ctx.real("bottom.g");
    double mu_max = 0.0, f_max = 0.0;
    for (const auto& r : rows) {
      mu_max = std::max(mu_max, r.mu_b);
      for (double f : {r.F_Y, r.F_lo, r.F_hi})
        if (std::isfinite(f)) f_max = std::max(f_max, f);
    }
    if (!(mu_max > 0)) mu_max = 0.5;
    auto ceil_nice = [](double v) {
      const double step = nice_step(0.0, v, 5);
      return std::ceil(v / step - 1e-9) * step;
    };
    const double x_hi = ceil_nice(mu_max * 1.08);
    for (const auto& r : spread)
      for (double f : {r.F_Y, r.F_lo, r.F_hi})
        if (std::isfinite(f)) f_max = std::max(f_max, f);
    f_max = std::max(f_max, kPaperSlope * x_hi * g * 0.5);
    const double y_hi = ceil_nice(f_max * 1.08);

    Canvas canvas(page.width_in, ctx.real("fig4.height"), page.dpi);
    const Rect all = canvas.bounds().inset(3.0);
    // The physical constants every number here is in units of.
    char top[128];
    const int e10 = int(std::floor(std::log10(g)));
    std::snprintf(
        top, sizeof top, "g = %.3g\\times10^{%d} k_n d/m, m: small-disk mass%s",
        g / std::pow(10.0, e10), e10,
        deltas.size() == 1 ? (", \\Delta = " + number_text(*deltas.begin()) + "d").c_str() : "");
    canvas.text({all.x1, all.y0}, top, TextStyle(6.5, HAlign::right, VAlign::top));
    const double mid = all.y0 + 0.5 * all.height() + 4.0;
    const Rect area_a{all.x0, all.y0 + 9.0, all.x1, mid - 2.0};
    const Rect area_b{all.x0, mid + 9.0, all.x1, all.y1};
    canvas.text({all.x0, all.y0}, "(a)", TextStyle(8.0, HAlign::left, VAlign::top));
    canvas.text({all.x0, mid}, "(b)", TextStyle(8.0, HAlign::left, VAlign::top));

    Panel p(canvas, area_a);
    p.x_axis(0.0, x_hi).y_axis(0.0, y_hi).x_label("\\mu_b").y_label("F^*_Y");
    p.fit_into(area_a);
    const double lx[2] = {0.0, x_hi};
    const double paper_y[2] = {0.0, kPaperSlope * x_hi * g};
    out.curves.add("mu_b", "1", "ends of the drawn lines").values = {0.0, x_hi};
    out.curves.add("F_Y_paper", "k_n d", "the paper's F_Y = 9.2e2 mu_b m g").values = {paper_y[0],
                                                                                       paper_y[1]};
    out.curves
        .add("F_Y_fit", "k_n d",
             "least-squares F_Y = s mu_b m g through 0 over the bracketed points (fit_slope)")
        .values = {0.0, slope * x_hi * g};
    const Stroke dashed(colors::black, 0.8, Dash::dashed);
    p.line(lx, paper_y, dashed);
    const Stroke fit_stroke(colors::red, 0.8);
    if (std::isfinite(slope)) {
      const double fit_y[2] = {0.0, slope * x_hi * g};
      p.line(lx, fit_y, fit_stroke);
    }
    Marker m;
    m.shape = MarkerShape::circle;
    m.filled = false;
    m.size = 4.5;
    m.line_width = 0.7;
    m.color = colors::blue;
    std::vector<double> mx, my, lo, hi, ux, uy, dx, dy;
    std::vector<double> rx, ry, rlo, rhi;  // (b): the ratio
    for (const auto& r : rows) {
      const double unit = r.mu_b * 1.0 * r.g;
      if (std::isfinite(r.F_Y)) {
        mx.push_back(r.mu_b);
        my.push_back(r.F_Y);
        lo.push_back(r.F_lo);
        hi.push_back(r.F_hi);
        rx.push_back(r.mu_b);
        ry.push_back(r.F_Y / unit);
        rlo.push_back(r.F_lo / unit);
        rhi.push_back(r.F_hi / unit);
      } else if (std::isfinite(r.F_lo) && r.F_lo > 0) {
        ux.push_back(r.mu_b);
        uy.push_back(r.F_lo);
      } else if (std::isfinite(r.F_hi)) {
        dx.push_back(r.mu_b);
        dy.push_back(r.F_hi);
      }
    }
    ErrorBarStyle eb;
    eb.color = m.color;
    eb.width = 0.6;
    p.error_bars(mx, lo, hi, eb);
    p.markers(mx, my, m);
    Marker up = m, down = m;
    up.shape = MarkerShape::triangle_up;
    down.shape = MarkerShape::triangle_down;
    p.markers(ux, uy, up);
    p.markers(dx, dy, down);
    p.draw_axes();
    auto number = [](double v) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3g", v);
      std::string s = buf;
      if (auto e = s.find("e+"); e != std::string::npos)
        s = s.substr(0, e) + "\\times10^{" + std::to_string(std::stoi(s.substr(e + 2))) + "}";
      return s;
    };
    std::vector<LegendEntry> legend = {
        {"simulation (bracket inside the marker, see b)", m, std::nullopt},
        {"9.2\\times10^{2}\\,\\mu_b mg (paper)", std::nullopt, dashed}};
    if (std::isfinite(slope))
      legend.push_back(
          {"fit through 0: " + number(slope) + "\\,\\mu_b mg", std::nullopt, fit_stroke});
    if (!ux.empty()) legend.push_back({"stuck at every force (F_Y above)", up, std::nullopt});
    if (!dx.empty()) legend.push_back({"moving at every force (F_Y below)", down, std::nullopt});
    p.legend(legend, Corner::top_left);

    // (b): F_Y / (mu_b m g) with its bracket, the packings' spread beside it.
    std::vector<double> sx, sy, slo, shi;
    for (const auto& r : spread)
      if (std::isfinite(r.F_Y)) {
        const double unit = r.mu_b * 1.0 * r.g;
        // Beside the point, one step each, so equal brackets stay apart.
        sx.push_back(r.mu_b + 0.014 * x_hi * double(sx.size() + 1));
        sy.push_back(r.F_Y / unit);
        slo.push_back(r.F_lo / unit);
        shi.push_back(r.F_hi / unit);
      }
    double r_lo = kPaperSlope, r_hi = kPaperSlope;
    for (const auto* v : {&rlo, &rhi, &slo, &shi})
      for (double x : *v) {
        r_lo = std::min(r_lo, x);
        r_hi = std::max(r_hi, x);
      }
    if (std::isfinite(slope)) {
      r_lo = std::min(r_lo, slope);
      r_hi = std::max(r_hi, slope);
    }
    const double pad = 0.25 * std::max(r_hi - r_lo, 0.05 * kPaperSlope);
    const double step = nice_step(r_lo - pad, r_hi + pad, 4);
    Panel q(canvas, area_b);
    q.x_axis(0.0, x_hi)
        .y_axis(std::floor((r_lo - pad) / step) * step, std::ceil((r_hi + 2.2 * pad) / step) * step)
        .x_label("\\mu_b")
        .y_label("F^*_Y / (\\mu_b mg)");
    q.fit_into(area_b);
    const double paper_r[2] = {kPaperSlope, kPaperSlope};
    q.line(lx, paper_r, dashed);
    if (std::isfinite(slope)) {
      const double fit_r[2] = {slope, slope};
      q.line(lx, fit_r, fit_stroke);
    }
    ErrorBarStyle rb = eb;
    rb.cap = 3.0;
    q.error_bars(rx, rlo, rhi, rb);
    q.markers(rx, ry, m);
    Marker seed = m;
    seed.color = colors::gray;
    seed.size = 3.0;
    seed.filled = true;
    ErrorBarStyle sb = rb;
    sb.color = colors::gray;
    q.error_bars(sx, slo, shi, sb);
    q.markers(sx, sy, seed);
    q.draw_axes();
    std::vector<LegendEntry> legend_b = {
        {"bar: largest stuck to smallest moving F", m, std::nullopt}};
    if (!sx.empty())
      legend_b.push_back({"the same search on " + std::to_string(sx.size()) + " other packings",
                          seed, std::nullopt});
    q.legend(legend_b, Corner::top_left);
    PlotFrame::of(q, canvas, false, false).store(out.extra, "ratio");
    PlotFrame::of(p, canvas, false, false).store(out.extra, "fy");
    out.files = figure_files(canvas);
    out.summary = {{"points", rows.size()}, {"fit_slope", slope}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"fig4.height", "bottom.mu_b", "bottom.g", "pack.seed", "scene.Delta"};
  }
};

}  // namespace

const pipeline::Stage& fig4_stage() {
  static const Fig4Stage stage;
  return stage;
}

}  // namespace granudrag::figures
