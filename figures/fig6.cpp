// Fig. 6: |x_i|, i = 1..35, of the Airy coefficients X fitted to the
// intruders' surface stresses (the symmetric fit: the mean of the upper and
// the mirrored lower intruder), on a log axis; open circles positive x_i,
// filled circles negative (the caption).
//
// Inputs: the `fit` artifact of the first stress_fields point (X, X_err) and
// the `stress` artifact at that point (F_drag). Drawn as |x_i|/(F_drag/(pi d)),
// so that the two-term function of Sec. 4 (E = -F/(pi d), B1 = F/(pi d)) is
// at 1; bars +-1 standard error over seeds (X_err). A coefficient within two
// standard errors of zero has no meaningful sign: it is drawn as a grey
// down-triangle at its upper bound |x_i| + 2 sigma instead of a circle with a
// bar down to the axis. The log axis ends a little above the largest value
// (room for the group names), not at the next decade. Ticks at the first index of each group
// (1 = E, 5 = A1, 13 = A'1, 21 = B1, 29 = B'2, and 35), thin grey lines
// between the groups, the groups named along the top, E and B1 labelled.
#include <cmath>

#include "figures/figures.h"
#include "figures/stress_figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

constexpr int kUnknowns = 35;

// Paper order: x1 = E, x2 = F, x3 = G, x4 = D0, A1..A8, A'1..A'8, B1..B8, B'2..B'8.
struct Coefficient {
  int group;  // 0: E, F, G, D0; 1: A; 2: A'; 3: B; 4: B'
  int n;      // order (0 for E, F, G, D0)
  std::string markup;
};

Coefficient coefficient(int i) {  // i = 1..35
  if (i <= 4) {
    static const char* const first[4] = {"E", "F", "G", "D_0"};
    return {0, 0, first[i - 1]};
  }
  if (i <= 12) return {1, i - 4, "A_{" + std::to_string(i - 4) + "}"};
  if (i <= 20) return {2, i - 12, "A\\prime_{" + std::to_string(i - 12) + "}"};
  if (i <= 28) return {3, i - 20, "B_{" + std::to_string(i - 20) + "}"};
  return {4, i - 27, "B\\prime_{" + std::to_string(i - 27) + "}"};
}

class Fig6Stage final : public StressFigureStage {
 public:
  Fig6Stage() : StressFigureStage(kNeedFit | kNeedStress) {}
  std::string name() const override { return "fig6"; }
  int version() const override { return 5; }
  std::string description() const override {
    return "Fig. 6: |x_i| of the fitted Airy coefficients, open positive, filled negative";
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const StressArtifacts in = artifacts(ctx);
    const double unit = stress_unit(*in.stress);
    const auto& X = in.fit->f64("X");
    if (X.size() != kUnknowns)
      throw std::invalid_argument("fig6: X has " + std::to_string(X.size()) + " entries, not 35");
    const bool has_err = in.fit->has("X_err");
    const std::vector<double> zero(kUnknowns, 0.0);
    const auto& X_err = has_err ? in.fit->f64("X_err") : zero;

    FigureOutput out;
    Table& t = out.table;
    t.add("i", "1", "index of x_i in the paper's order (1 = E, 21 = B1)");
    t.add("group", "1", "0: E, F, G, D0; 1: A_n; 2: A'_n; 3: B_n; 4: B'_n");
    t.add("n", "1", "order n of the coefficient (0 for E, F, G, D0)");
    t.add("x", "k_n d", "fitted x_i");
    t.add("x_err", "k_n d", "standard error of x_i over seeds (0 for one seed)");
    t.add("x_star", "1", "x_i / (F_drag/(pi d))");
    t.add("abs_x_star", "1", "|x_i| / (F_drag/(pi d)), the plotted value");
    t.add("x_star_err", "1", "x_err / (F_drag/(pi d))");
    t.add("negative", "1", "1 where x_i < 0 (filled circle), 0 where x_i >= 0 (open circle)");
    t.add("significant", "1",
          "1 where |x_i| >= 2 x_err (drawn by sign), 0: within 2 sigma of zero (grey upper bound)");
    t.add("drawn_at", "1", "the plotted value: |x_i*|, or |x_i*| + 2 x_err* where not significant");
    std::string names;
    for (int i = 1; i <= kUnknowns; ++i) {
      const Coefficient c = coefficient(i);
      const double x = X[i - 1], e = X_err.at(i - 1);
      const bool significant = !(e > 0) || std::abs(x) >= 2.0 * e;
      t.row({double(i), double(c.group), double(c.n), x, e, x / unit, std::abs(x) / unit, e / unit,
             x < 0 ? 1.0 : 0.0, significant ? 1.0 : 0.0,
             (significant ? std::abs(x) : std::abs(x) + 2.0 * e) / unit});
      names += (i > 1 ? "," : "") + c.markup;
    }
    out.extra.set_attribute("coefficient_names", names);
    out.extra.put_scalar("sigma_unit", unit, "k_n", "F_drag/(pi d) used for x_i*");
    out.extra.set_attribute("point", in.point);

    // Log range over decades covering every nonzero |x_i*|.
    const auto& ax = t["abs_x_star"].values;
    const auto& drawn = t["drawn_at"].values;
    const auto& sig = t["significant"].values;
    double amin = INFINITY, amax = 0.0;
    for (int k = 0; k < kUnknowns; ++k) {
      const double top = sig[k] != 0 ? ax[k] + t["x_star_err"].values[k] : drawn[k];
      if (drawn[k] > 0)
        amin = std::min(amin, sig[k] != 0 ? ax[k] - t["x_star_err"].values[k] : drawn[k]);
      amax = std::max(amax, top);
    }
    if (!(amax > 0)) amax = 1.0;
    if (!(amin > 0) || !std::isfinite(amin)) amin = amax * 1e-3;
    const double y_lo = std::pow(10.0, std::floor(std::log10(amin) - 0.3));
    const double y_hi = amax * std::pow(10.0, 0.75);  // room for the group names, no empty decade

    Canvas canvas(page.width_in, ctx.real("fig6.height"), page.dpi);
    Panel p(canvas, canvas.bounds());
    p.x_axis(0.0, 36.0).y_axis(y_lo, y_hi, Scale::log);
    std::vector<Tick> xt;
    for (int i : {1, 5, 13, 21, 29, 35}) xt.push_back({double(i), std::to_string(i), true});
    p.x_ticks(xt).x_label("i").y_label("|x_i|\\,/\\,(F_{drag}/(\\pi d))");
    if (std::log10(y_hi / y_lo) > 8) p.y_tick_target(4);
    p.fit_into(canvas.bounds().inset(3.0));
    // Group separators and names.
    const Stroke sep(Color::hex(0xbdbdbd), 0.4);
    TextStyle gs(6.5, HAlign::center, VAlign::top);
    gs.color = Color::hex(0x555555);
    const double label_y = y_hi / std::pow(y_hi / y_lo, 0.03);
    const double bounds[6] = {0.5, 4.5, 12.5, 20.5, 28.5, 35.5};
    static const char* const group_names[5] = {"E\\,F\\,G\\,D_0", "A_n", "A\\prime_n", "B_n",
                                               "B\\prime_n"};
    for (int g = 0; g < 5; ++g) {
      if (g > 0) {
        const double sx[2] = {bounds[g], bounds[g]}, sy[2] = {y_lo, y_hi};
        p.line(sx, sy, sep);
      }
      TextStyle gg = gs;
      if (g == 0) gg.font.size_pt = 5.5;  // four slots only
      p.text({0.5 * (bounds[g] + bounds[g + 1]), label_y}, group_names[g], gg);
    }
    Marker open, filled;
    open.shape = filled.shape = MarkerShape::circle;
    open.size = filled.size = 3.8;
    open.line_width = filled.line_width = 0.6;
    open.color = filled.color = colors::blue;
    open.filled = false;
    filled.filled = true;
    Marker bound = filled;
    bound.shape = MarkerShape::triangle_down;
    bound.color = colors::gray;
    bound.size = 3.4;
    std::vector<double> px, py, nx, ny, bx, blo, bhi, ux, uy;
    for (int k = 0; k < kUnknowns; ++k) {
      const double i = double(k + 1), a = ax[k], e = t["x_star_err"].values[k];
      if (sig[k] == 0) {  // sign not resolved: an upper bound
        ux.push_back(i);
        uy.push_back(drawn[k]);
        continue;
      }
      if (!(a > 0)) continue;
      if (e > 0) {
        bx.push_back(i);
        blo.push_back(std::max(a - e, y_lo));
        bhi.push_back(a + e);
      }
      (t["negative"].values[k] != 0 ? nx : px).push_back(i);
      (t["negative"].values[k] != 0 ? ny : py).push_back(a);
    }
    ErrorBarStyle eb;
    eb.color = colors::blue;
    eb.width = 0.5;
    eb.cap = 1.5;
    p.error_bars(bx, blo, bhi, eb);
    p.markers(px, py, open);
    p.markers(nx, ny, filled);
    p.markers(ux, uy, bound);
    // Labels beside x1 = E and x21 = B1.
    TextStyle ls(7.0, HAlign::left, VAlign::middle);
    for (int k : {0, 20}) {
      if (!(ax[k] > 0)) continue;
      const Vec2 at = p.map(double(k + 1), ax[k]);
      canvas.text({at.x + 3.5, at.y}, k == 0 ? "E" : "B_1", ls);
    }
    p.draw_axes();
    std::vector<LegendEntry> legend = {{"x_i > 0", open, std::nullopt},
                                       {"x_i < 0", filled, std::nullopt}};
    if (!ux.empty())
      legend.push_back({"|x_i| < 2\\sigma: bound |x_i| + 2\\sigma", bound, std::nullopt});
    p.legend(legend, Corner::bottom_left);
    PlotFrame::of(p, canvas, false, true).store(out.extra, "spectrum");
    out.files = figure_files(canvas);
    out.summary = {{"E_star", X[0] / unit}, {"B1_star", X[20] / unit}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override { return {"fig6.height"}; }
};

}  // namespace

const pipeline::Stage& fig6_stage() {
  static const Fig6Stage stage;
  return stage;
}

}  // namespace granudrag::figures
