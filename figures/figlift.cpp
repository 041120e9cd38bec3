// Lift on the intruders against F*_drag: the figure the paper's Sec. 4
// argues about (attraction) and Fig. 9 shows for the stuck pair only.
//
// Inputs: the `steady` points of fig2_delta, fig2_phi and figA1_three (every
// run with two or more intruders). For each run, the lift of the two outer
// intruders (positive = attraction toward the other intruder; upper -F_y,
// lower +F_y, averaged over the run's production window like V) is drawn as
// their mean relative to the drag force, L/F_drag, with a bar of +-(e_u +
// e_l)/2, e the standard errors of the two: the two intruders' lifts are
// correlated through the shared flow, so their errors are added linearly
// rather than in quadrature. Two panels as in Fig. 2: (a) every Delta at the
// base phi with the three intruders, (b) every phi at the base Delta; the
// series keep their Fig. 2 styles. Stuck runs are filled markers (their lift
// is that of a bed at rest), moving runs open; a dotted line marks zero.
#include <algorithm>
#include <cmath>
#include <map>

#include "figures/figures.h"
#include "figures/fv.h"

namespace granudrag::figures {

namespace {

using namespace render;

const std::vector<std::string> kExperiments = {"fig2_delta", "fig2_phi", "figA1_three"};

struct LiftPoint {
  int n_intruder = 2;
  double delta = 0, phi = 0, force = 0;
  double lift = 0, lift_error = 0;  // mean of the outer two, k_n d
  bool stuck = false;
};

class FigLiftStage final : public FigureStage {
 public:
  std::string name() const override { return "figlift"; }
  int version() const override { return 3; }
  std::string description() const override {
    return "lift on the outer intruders over F_drag against F_drag, by Delta and phi";
  }
  std::vector<std::string> upstream() const override { return {"steady"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (const auto& p : experiment_points(config, kExperiments, "steady"))
      out.push_back({p.name, "steady", p.overrides});
    return out;
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const FvDefaults def{ctx.real("scene.Delta"), ctx.real("scene.phi"),
                         static_cast<int>(ctx.integer("scene.N_intruder"))};
    // One point per (N, Delta, phi, F): a run in two experiments counts once.
    std::map<std::tuple<int, double, double, double>, LiftPoint> points;
    for (const auto& n : input_names(ctx)) {
      const ParsedPoint pp = point_of(ctx, n);
      const io::ArtifactData& s = ctx.input(n);
      LiftPoint p;
      p.n_intruder = static_cast<int>(pp.get("scene.N_intruder", def.n_intruder));
      if (p.n_intruder < 2 || !s.has("lift")) continue;
      p.delta = pp.get("scene.Delta", def.delta);
      p.phi = pp.get("scene.phi", def.phi);
      p.force = s.scalar("F_drag");
      const PairLift pl = pair_lift(s);
      p.lift = pl.lift;
      p.lift_error = pl.error;
      p.stuck = s.has_attribute("state") && s.attribute("state") == "stuck";
      points[{p.n_intruder, p.delta, p.phi, p.force}] = p;
    }

    FigureOutput out;
    Table& t = out.table;
    t.add("N_intruder", "1", "number of intruders");
    t.add("Delta", "d", "intruder spacing");
    t.add("phi", "1", "packing fraction");
    t.add("F_drag", "k_n d", "drag force on each intruder");
    t.add("lift", "k_n d", "mean lift of the two outer intruders (> 0 attractive)");
    t.add("lift_error", "k_n d", "(e_upper + e_lower) / 2, the standard errors added linearly");
    t.add("lift_over_F", "1", "lift / F_drag, the plotted value");
    t.add("stuck", "1", "1 if the run was stuck (filled marker)");
    for (const auto& [k, p] : points)
      t.row({double(p.n_intruder), p.delta, p.phi, p.force, p.lift, p.lift_error, p.lift / p.force,
             p.stuck ? 1.0 : 0.0});

    // Series and panels as in Fig. 2.
    struct Series {
      int n;
      double delta, phi;
      std::vector<const LiftPoint*> pts;
    };
    std::vector<Series> a, b;
    auto add = [](std::vector<Series>& into, const LiftPoint& p) {
      for (auto& s : into)
        if (s.n == p.n_intruder && s.delta == p.delta && s.phi == p.phi) {
          s.pts.push_back(&p);
          return;
        }
      into.push_back({p.n_intruder, p.delta, p.phi, {&p}});
    };
    for (const auto& [k, p] : points) {
      if (p.n_intruder == 3 || p.phi == def.phi) add(a, p);
      if (p.n_intruder == 2 && p.delta == def.delta) add(b, p);
    }
    auto by_phi = [](const Series& x, const Series& y) { return x.phi < y.phi; };
    std::stable_sort(b.begin(), b.end(), by_phi);
    const bool two_panels = b.size() > 1;

    double f_lo = INFINITY, f_hi = -INFINITY;
    for (const auto& [k, p] : points) {
      f_lo = std::min(f_lo, p.force);
      f_hi = std::max(f_hi, p.force);
    }
    if (!std::isfinite(f_lo)) {
      f_lo = 0.0;
      f_hi = 0.05;
    }
    const auto [x_lo, x_hi] = fv_force_range(f_lo, f_hi);
    // Each panel's own L/F range (zero included), with room for the legend.
    auto range = [](const std::vector<Series>& series, double legend_lines) {
      double lo = 0.0, hi = 0.0;
      for (const auto& s : series)
        for (const LiftPoint* q : s.pts) {
          lo = std::min(lo, (q->lift - q->lift_error) / q->force);
          hi = std::max(hi, (q->lift + q->lift_error) / q->force);
        }
      const double span = std::max(hi - lo, 0.02);
      return std::pair{lo - 0.08 * span, hi + (0.12 + 0.11 * legend_lines) * span};
    };

    Canvas canvas(page.width_in, ctx.real("figlift.height"), page.dpi);
    const Rect all = canvas.bounds().inset(3.0);
    auto draw = [&](const Rect& area, const std::vector<Series>& series, const std::string& tag,
                    bool by_delta, bool notes, const std::string& store_as) {
      const auto [y_lo, y_hi] = range(series, double(series.size()) + (notes ? 2.0 : 0.0));
      canvas.text({area.x0, area.y0}, tag, TextStyle(8.0, HAlign::left, VAlign::top));
      const Rect pa{area.x0, area.y0 + 10.0, area.x1, area.y1};
      Panel p(canvas, pa);
      p.x_axis(x_lo, x_hi).y_axis(y_lo, y_hi).x_label("F^*_{drag}").y_label("L / F_{drag}");
      p.fit_into(pa);
      const double zx[2] = {x_lo, x_hi}, zy[2] = {0.0, 0.0};
      p.line(zx, zy, Stroke(colors::gray, 0.5, Dash::dotted));
      std::vector<LegendEntry> legend;
      for (const auto& s : series) {
        Marker m = fv_series_marker(s.n, s.delta, s.phi, def);
        std::vector<double> x, y, lo, hi, sx, sy;
        for (const LiftPoint* q : s.pts) {
          const double r = q->lift / q->force, e = q->lift_error / q->force;
          x.push_back(q->force);
          y.push_back(r);
          lo.push_back(r - e);
          hi.push_back(r + e);
          if (q->stuck) {
            sx.push_back(q->force);
            sy.push_back(r);
          }
        }
        ErrorBarStyle eb;
        eb.color = m.color;
        eb.cap = 0.0;
        p.error_bars(x, lo, hi, eb);
        p.markers(x, y, m);
        Marker filled = m;
        filled.filled = true;
        p.markers(sx, sy, filled);
        std::string label;
        if (s.n == 3)
          label = "three, \\Delta = " + number_text(s.delta) + "d";
        else if (by_delta)
          label = "\\Delta = " + number_text(s.delta) + "d";
        else
          label = "\\varphi = " + fv_phi_text(s.phi);
        legend.push_back({label, m, std::nullopt});
      }
      p.draw_axes();
      if (notes) {
        legend.push_back(
            {"filled: stuck; bars: errors added linearly", std::nullopt, std::nullopt});
        legend.push_back({"L > 0: attraction", std::nullopt, std::nullopt});
      }
      p.legend(legend, Corner::top_left);
      PlotFrame::of(p, canvas, false, false).store(out.extra, store_as);
    };
    const std::string phi_text = fv_phi_text(def.phi);
    if (two_panels) {
      const double mid = all.y0 + 0.5 * all.height();
      draw({all.x0, all.y0, all.x1, mid - 2.0}, a, "(a) \\varphi = " + phi_text, true, false,
           "lift");
      draw({all.x0, mid + 2.0, all.x1, all.y1}, b, "(b) \\Delta = " + number_text(def.delta) + "d",
           false, true, "lift_phi");
    } else {
      draw(all, a, "\\varphi = " + phi_text, true, true, "lift");
    }
    out.files = figure_files(canvas);
    out.summary = {{"points", points.size()}, {"panels", two_panels ? 2 : 1}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figlift.height", "scene.Delta", "scene.phi", "scene.N_intruder"};
  }
};

}  // namespace

const pipeline::Stage& figlift_stage() {
  static const FigLiftStage stage;
  return stage;
}

}  // namespace granudrag::figures
