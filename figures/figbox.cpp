// The yield force and the steady speed against the box width Lx: how much
// of the paper's F_Y belongs to its box (configs/extensions.yaml, part 1;
// docs/extensions.md).
//
// Inputs: every `yield` point of box_yield_* with its `size` (the box App.
// A's rule gives: Lx, Ly, the disk counts), and every `steady` point of
// box_steady_* with its `drag` run (the final snapshot). Two families of
// boxes: nu = Ly/Lx fixed at the base 1.5 (box_*_nu: N grows as Lx^2), and
// Ly fixed at the base box's (box_*_ly<Lx>: N grows as Lx). The base box
// (the config's scene.N and scene.aspect_ratio) belongs to both.
//
// Panels, Lx on a log axis:
//  (a) F_Y / (mu_b m g) of each packing (small grey points, bar: the
//      search's bracket [F_lo, F_hi]) and the mean over packings +- its
//      standard error (one packing: the half bracket) for each family; the
//      paper's 9.2e2 (Fig. 4) dashed; a dotted line through the base box's
//      mean growing like Lx (the resisting mass of a strip across the box).
//  (b) V at each drag force against Lx, mean +- standard error over
//      packings; a run that ended stuck counts as V = 0 and is drawn filled.
//  (c) the width of a strip across the periodic box with the mass each
//      measure gives (analysis/bed_structure.h): from F_Y, w_Y = F_Y /
//      (mu_b g rho Lx), and from the bed's momentum in the final snapshot of
//      the moving runs at the largest force, w = (sum m vx / V) / (rho Lx).
//      A width that stays put as Lx grows means a mass proportional to Lx.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "analysis/bed_structure.h"
#include "figures/figures.h"
#include "figures/fv.h"

namespace granudrag::figures {

namespace {

using namespace render;

constexpr double kPaperRatio = 9.2e2;  // F_Y / (mu_b m g), paper Fig. 4

const std::vector<std::string> kYield = {"box_yield_nu", "box_yield_ly31", "box_yield_ly124",
                                         "box_yield_ly248"};
const std::vector<std::string> kSteady = {"box_steady_nu", "box_steady_ly31", "box_steady_ly124",
                                          "box_steady_ly248"};

bool nu_family(const std::string& experiment) {
  return experiment.size() >= 3 && experiment.compare(experiment.size() - 3, 3, "_nu") == 0;
}

class FigBoxStage final : public FigureStage {
 public:
  std::string name() const override { return "figbox"; }
  int version() const override { return 4; }
  std::string description() const override {
    return "F_Y/(mu_b m g), V and the carried strip against the box width Lx (two box families)";
  }
  std::vector<std::string> upstream() const override { return {"size", "yield", "drag", "steady"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (const auto& p : experiment_points(config, kYield, "yield")) {
      out.push_back({"yield:" + p.name, "yield", p.overrides});
      out.push_back({"size:" + p.name, "size", p.overrides});
    }
    for (const auto& p : experiment_points(config, kSteady, "steady")) {
      out.push_back({"steady:" + p.name, "steady", p.overrides});
      out.push_back({"drag:" + p.name, "drag", p.overrides});
    }
    return out;
  }

  // Drawn only for a config that has the study's experiments.
  bool in_default_run(const io::Config& config) const override {
    return !figure_inputs(config).empty();
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const double mu_b = ctx.real("bottom.mu_b"), g = ctx.real("bottom.g");
    const double base_N = double(ctx.integer("scene.N")), base_nu = ctx.real("scene.aspect_ratio");
    const double s2 = ctx.real("scene.size_ratio") * ctx.real("scene.size_ratio");
    const double D = ctx.real("scene.D");
    const double unit = mu_b * 1.0 * g;  // mu_b m g, m the small-disk mass

    struct Run {
      int family = 0;  // 0: nu fixed, 1: Ly fixed
      bool is_yield = false, base = false;
      double N = 0, nu = 0, Lx = 0, Ly = 0, seed = 0, density = 0;
      double F = NAN, F_Y = NAN, F_lo = NAN, F_hi = NAN, w_Y = NAN;
      double V = NAN, V_error = NAN, carried = NAN, w = NAN;
      int state = 2;
      int creeping = 0;     // probes that ended on max_time still creeping, counted as moving
      bool steady = false;  // steady runs: the steady stage's quality is "steady"
      std::string status;
    };
    std::vector<Run> runs;
    std::set<double> deltas;
    for (const auto& name : input_names(ctx)) {
      const bool yield = name.rfind("yield:", 0) == 0, steady = name.rfind("steady:", 0) == 0;
      if (!yield && !steady) continue;
      const std::string point = name.substr(name.find(':') + 1);
      const ParsedPoint pp = point_of(ctx, name);
      Run r;
      r.family = nu_family(pp.experiment) ? 0 : 1;
      r.N = pp.get("scene.N", base_N);
      r.nu = pp.get("scene.aspect_ratio", base_nu);
      r.base = r.N == base_N && r.nu == base_nu;
      deltas.insert(pp.get("scene.Delta", ctx.real("scene.Delta")));
      r.seed = pp.get("pack.seed", double(ctx.integer("pack.seed")));
      const double n_intruder = pp.get("scene.N_intruder", double(ctx.integer("scene.N_intruder")));
      const double intruder_area = n_intruder * std::numbers::pi * 0.25 * D * D;
      if (yield) {
        const io::ArtifactData& y = ctx.input(name);
        const io::ArtifactData& sz = ctx.input("size:" + point);
        r.is_yield = true;
        r.Lx = sz.scalar("Lx");
        r.Ly = sz.scalar("Ly");
        r.density = analysis::bed_density(
            double(sz.scalar_int("n_small")) + s2 * double(sz.scalar_int("n_large")), r.Lx, r.Ly,
            intruder_area);
        r.F_Y = y.scalar("F_Y");
        r.F_lo = y.scalar("F_lo");
        r.F_hi = y.scalar("F_hi");
        r.status = y.attribute("status");
        if (y.has("probes_creeping_on_max_time"))
          r.creeping = int(y.scalar_int("probes_creeping_on_max_time"));
        r.w_Y = analysis::strip_width(r.F_Y / (mu_b * g), r.density, r.Lx);
      } else {
        const io::ArtifactData& st = ctx.input(name);
        const io::ArtifactData& dr = ctx.input("drag:" + point);
        r.F = st.scalar("F_drag");
        r.state = state_code(st);
        r.steady = st.has_attribute("quality") && st.attribute("quality") == "steady";
        r.V = r.state == 0 ? 0.0 : st.scalar("V");
        r.V_error = r.state == 0 ? 0.0 : st.scalar("V_error");
        const analysis::BedSnapshot bed{dr.f64("final_state/x"),     dr.f64("final_state/y"),
                                        dr.f64("final_state/vx"),    dr.f64("final_state/radius"),
                                        dr.f64("final_state/mass"),  dr.i64("final_state/kind"),
                                        dr.scalar("final_state/lx"), dr.scalar("final_state/ly")};
        r.Lx = bed.lx;
        r.Ly = bed.ly;
        const analysis::CarriedMass c = analysis::carried_mass(bed);
        r.density = c.bed_density;
        if (r.state == 2) {
          r.carried = c.mass;
          r.w = c.strip_width;
        }
      }
      runs.push_back(r);
      if (r.base && r.family == 0) {  // the base box is also the Ly-fixed family's
        Run copy = r;
        copy.family = 1;
        runs.push_back(copy);
      }
    }
    std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
      return std::tie(a.family, a.is_yield, a.Lx, a.F, a.seed) <
             std::tie(b.family, b.is_yield, b.Lx, b.F, b.seed);
    });

    FigureOutput out;
    Table& t = out.table;
    t.add_coded("family", "box family", {"nu_fixed", "Ly_fixed"});
    t.add_coded("kind", "what the row measures", {"yield_search", "steady_run"});
    t.add("N", "1", "disks, wall disks included");
    t.add("aspect_ratio", "1", "nu of App. A's rule");
    t.add("Lx", "d", "box width along the drag (periodic)");
    t.add("Ly", "d", "box height between the walls");
    t.add("pack_seed", "1", "packing");
    t.add("F_drag", "k_n d", "drag force on each intruder (steady runs)");
    t.add("F_Y", "k_n d", "yield force, midpoint of the bracket (yield searches)");
    t.add("F_lo", "k_n d", "largest force at which the pair was stuck");
    t.add("F_hi", "k_n d", "smallest force at which it moved");
    t.add("F_Y_over_mu_b_m_g", "1", "F_Y / (mu_b m g), m the small-disk mass");
    t.add("strip_width_yield", "d", "w_Y = F_Y / (mu_b g rho Lx)");
    t.add("creeping_probes", "1",
          "probes of the search still creeping at drag.max_time, counted as moving (open grey)");
    t.add_coded("state", "steady state of the run", {"stuck", "creeping", "moving"});
    t.add("V", "d/sqrt(m/k_n)", "steady speed (0 for a stuck run)");
    t.add("V_error", "d/sqrt(m/k_n)", "standard error of V");
    t.add("steady", "1", "1 if the run passed the stationarity test (quality steady)");
    t.add("carried_mass", "m", "bed momentum along x over V, final snapshot (moving runs)");
    t.add("strip_width", "d", "carried_mass / (rho Lx)");
    t.add("bed_density", "m/d^2", "rho: mobile mass over the box area left by the intruders");
    for (const Run& r : runs)
      t.row({double(r.family),
             r.is_yield ? 0.0 : 1.0,
             r.N,
             r.nu,
             r.Lx,
             r.Ly,
             r.seed,
             r.F,
             r.F_Y,
             r.F_lo,
             r.F_hi,
             r.F_Y / unit,
             r.w_Y,
             r.is_yield ? double(r.creeping) : NAN,
             r.is_yield ? NAN : double(r.state),
             r.V,
             r.V_error,
             r.is_yield ? NAN : (r.steady ? 1.0 : 0.0),
             r.carried,
             r.w,
             r.density});

    // Aggregates per family and box (and force).
    struct Agg {
      double Lx;
      PackingMean value;
      int flagged = 0;  // V: runs that were stuck, creeping or not steady by max_time
    };
    std::map<int, std::vector<Agg>> ratio, strip_yield, strip_carried;
    std::map<std::pair<int, double>, std::vector<Agg>> speed;
    std::set<double> forces;
    for (const Run& r : runs)
      if (!r.is_yield) forces.insert(r.F);
    const double f_top = forces.empty() ? NAN : *forces.rbegin();
    for (int fam = 0; fam < 2; ++fam) {
      std::map<double, std::vector<const Run*>> by_lx;
      for (const Run& r : runs)
        if (r.family == fam) by_lx[r.Lx].push_back(&r);
      for (const auto& [lx, rs] : by_lx) {
        std::vector<double> q, wy, wc;
        std::map<double, std::vector<double>> v;
        std::map<double, int> flagged;
        std::map<double, double> run_error;  // one packing: that run's own error
        double half_bracket = NAN;
        for (const Run* r : rs) {
          if (r->is_yield) {
            q.push_back(r->F_Y / unit);
            wy.push_back(r->w_Y);
            half_bracket = 0.5 * (r->F_hi - r->F_lo) / unit;
          } else {
            v[r->F].push_back(r->V);
            flagged[r->F] += r->state != 2 || !r->steady;
            run_error[r->F] = r->V_error;
            if (r->F == f_top) wc.push_back(r->w);
          }
        }
        if (!q.empty()) {
          ratio[fam].push_back({lx, packing_mean(q, half_bracket)});
          const double half_width = half_bracket * unit / (mu_b * g) / (rs.front()->density * lx);
          strip_yield[fam].push_back({lx, packing_mean(wy, half_width)});
        }
        for (const auto& [f, vs] : v)
          speed[{fam, f}].push_back({lx, packing_mean(vs, run_error[f]), flagged[f]});
        if (!wc.empty()) strip_carried[fam].push_back({lx, packing_mean(wc)});
      }
    }
    // The aggregates as extra datasets, for the report and docs.
    Table& agg = out.curves;
    agg.add_coded("family", "box family", {"nu_fixed", "Ly_fixed"});
    agg.add_coded("quantity", "what the row averages over packings",
                  {"F_Y_over_mu_b_m_g", "strip_width_yield", "strip_width_carried", "V"});
    agg.add("Lx", "d", "box width");
    agg.add("F_drag", "k_n d", "drag force (V rows)");
    agg.add("mean", "1", "mean over packings (unit of the quantity)");
    agg.add("error", "1",
            "standard error of the mean (one packing: half the yield bracket, or V's own error)");
    agg.add("packings", "1", "packings averaged");
    agg.add("flagged", "1", "V rows: runs stuck, creeping or not steady by max_time (grey ring)");
    for (int fam = 0; fam < 2; ++fam) {
      for (const auto& a : ratio[fam])
        agg.row({double(fam), 0.0, a.Lx, NAN, a.value.mean, a.value.error, double(a.value.n), 0.0});
      for (const auto& a : strip_yield[fam])
        agg.row({double(fam), 1.0, a.Lx, NAN, a.value.mean, a.value.error, double(a.value.n), 0.0});
      for (const auto& a : strip_carried[fam])
        agg.row(
            {double(fam), 2.0, a.Lx, f_top, a.value.mean, a.value.error, double(a.value.n), 0.0});
      for (double f : forces)
        for (const auto& a : speed[{fam, f}])
          agg.row({double(fam), 3.0, a.Lx, f, a.value.mean, a.value.error, double(a.value.n),
                   double(a.flagged)});
    }

    // ---- drawing
    std::set<double> lxs;
    for (const Run& r : runs) lxs.insert(r.Lx);
    const double lx_lo = lxs.empty() ? 20.0 : *lxs.begin() / 1.3;
    const double lx_hi = lxs.empty() ? 300.0 : *lxs.rbegin() * 1.3;
    std::vector<Tick> lx_ticks;
    // One labelled tick per box size: the two families' integer Lx of one
    // nominal size (31 and 32) share the first one's tick.
    for (double lx : lxs)
      if (lx_ticks.empty() || lx > 1.1 * lx_ticks.back().value)
        lx_ticks.push_back({lx, number_text(lx), true});
    const Marker fam_marker[2] = {{MarkerShape::circle, 4.5, colors::blue, false},
                                  {MarkerShape::square, 4.2, colors::red, false}};
    const std::string fam_label[2] = {"\\nu = Ly/Lx = " + number_text(base_nu),
                                      "L_y fixed (N \\propto L_x)"};
    // Families side by side at each Lx (a few per cent of a decade apart).
    auto shift = [](double lx, int fam) { return lx * (fam == 0 ? 0.97 : 1.03); };

    Canvas canvas(page.width_in, ctx.real("figbox.height"), page.dpi);
    const Rect all = canvas.bounds().inset(3.0);
    char top[160];
    std::string delta_text;
    for (double d : deltas) delta_text += (delta_text.empty() ? "" : ", ") + number_text(d);
    std::snprintf(top, sizeof top, "\\Delta = %sd, \\mu_b = %s, m: small-disk mass",
                  delta_text.c_str(), number_text(mu_b).c_str());
    canvas.text({all.x1, all.y0}, top, TextStyle(6.5, HAlign::right, VAlign::top));
    const double h = (all.height() - 9.0) / 3.0;
    const Rect area[3] = {{all.x0, all.y0 + 9.0, all.x1, all.y0 + 9.0 + h - 3.0},
                          {all.x0, all.y0 + 9.0 + h + 3.0, all.x1, all.y0 + 9.0 + 2 * h - 3.0},
                          {all.x0, all.y0 + 9.0 + 2 * h + 3.0, all.x1, all.y1}};
    const char* tags[3] = {"(a)", "(b)", "(c)"};
    for (int k = 0; k < 3; ++k)
      canvas.text({area[k].x0, area[k].y0 - 9.0 + (k == 0 ? 0.0 : 0.0)}, tags[k],
                  TextStyle(8.0, HAlign::left, VAlign::top));

    auto range_of = [](std::initializer_list<const std::vector<double>*> vs, double lo, double hi) {
      for (const auto* v : vs)
        for (double x : *v)
          if (std::isfinite(x)) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
          }
      return std::pair{lo, hi};
    };

    // (a) F_Y / (mu_b m g)
    {
      std::vector<double> sx, sy, slo, shi, cx, cy;
      for (const Run& r : runs)
        if (r.is_yield && std::isfinite(r.F_Y) && !(r.family == 1 && r.base)) {
          sx.push_back(shift(r.Lx, r.family) * (1.0 + 0.012 * (r.seed - 2.0)));
          sy.push_back(r.F_Y / unit);
          slo.push_back(r.F_lo / unit);
          shi.push_back(r.F_hi / unit);
          if (r.creeping > 0) {
            cx.push_back(sx.back());
            cy.push_back(sy.back());
          }
        }
      const double base_mean = [&]() -> double {
        for (const auto& a : ratio[0])
          for (const Run& r : runs)
            if (r.base && r.Lx == a.Lx) return a.value.mean / a.Lx;
        return std::nan("");
      }();
      auto [lo, hi] = range_of({&slo, &shi}, kPaperRatio, kPaperRatio);
      const double pad = 0.12 * (hi - lo);
      Panel p(canvas, area[0]);
      p.x_axis(lx_lo, lx_hi, Scale::log).y_axis(std::max(0.0, lo - pad), hi + 3.0 * pad);
      p.x_ticks(lx_ticks).x_label("L_x / d").y_label("F^*_Y / (\\mu_b mg)");
      p.fit_into(area[0]);
      const double lx_line[2] = {lx_lo, lx_hi};
      const double paper[2] = {kPaperRatio, kPaperRatio};
      const Stroke dashed(colors::black, 0.7, Dash::dashed),
          dotted(colors::gray, 0.7, Dash::dotted);
      p.line(lx_line, paper, dashed);
      if (std::isfinite(base_mean)) {
        const double prop[2] = {base_mean * lx_lo, base_mean * lx_hi};
        p.line(lx_line, prop, dotted);
        out.extra.put("proportional_line", {base_mean * lx_lo, base_mean * lx_hi}, "1",
                      "F_Y/(mu_b m g) growing like Lx through the base box's mean, at Lx_lo, "
                      "Lx_hi");
      }
      ErrorBarStyle sb;
      sb.color = colors::gray;
      sb.cap = 0.0;
      sb.width = 0.4;
      Marker seed{MarkerShape::circle, 2.2, colors::gray, true};
      p.error_bars(sx, slo, shi, sb);
      p.markers(sx, sy, seed);
      Marker creeping_seed = seed;
      creeping_seed.filled = false;
      creeping_seed.size = 3.2;
      p.markers(cx, cy, creeping_seed);
      std::vector<LegendEntry> legend;
      for (int fam = 0; fam < 2; ++fam) {
        std::vector<double> x, y, l, u;
        for (const auto& a : ratio[fam]) {
          x.push_back(shift(a.Lx, fam));
          y.push_back(a.value.mean);
          l.push_back(a.value.mean - a.value.error);
          u.push_back(a.value.mean + a.value.error);
        }
        ErrorBarStyle eb;
        eb.color = fam_marker[fam].color;
        p.error_bars(x, l, u, eb);
        p.line(x, y, Stroke(fam_marker[fam].color, 0.5));
        p.markers(x, y, fam_marker[fam]);
        if (!x.empty()) legend.push_back({fam_label[fam], fam_marker[fam], std::nullopt});
      }
      p.draw_axes();
      legend.push_back({"one packing (bar: its bracket)", seed, std::nullopt});
      if (!cx.empty())
        legend.push_back(
            {"open: a probe creeping at its end, taken as moving", creeping_seed, std::nullopt});
      legend.push_back({"9.2\\times10^{2} (paper, Fig. 4)", std::nullopt, dashed});
      if (std::isfinite(base_mean)) legend.push_back({"\\propto L_x", std::nullopt, dotted});
      p.legend(legend, Corner::top_left);
      PlotFrame::of(p, canvas, true, false).store(out.extra, "yield");
    }

    // (b) V against Lx, by force.
    {
      const Color force_color[4] = {colors::green, colors::purple, colors::orange, colors::sky};
      std::vector<double> all_hi;
      for (const auto& [k, as] : speed)
        for (const auto& a : as)
          all_hi.push_back(a.value.mean + (std::isfinite(a.value.error) ? a.value.error : 0.0));
      auto [lo, hi] = range_of({&all_hi}, 0.0, 1e-3);
      Panel p(canvas, area[1]);
      p.x_axis(lx_lo, lx_hi, Scale::log).y_axis(0.0, hi * 1.45);
      p.x_ticks(lx_ticks).x_label("L_x / d").y_label("V^*");
      p.fit_into(area[1]);
      std::vector<LegendEntry> legend;
      int fi = 0;
      const Marker ring{MarkerShape::circle, 8.0, colors::gray, false, colors::transparent, 0.5};
      bool any_ring = false;
      for (double f : forces) {
        const Color c = force_color[fi++ % 4];
        for (int fam = 0; fam < 2; ++fam) {
          std::vector<double> x, y, l, u, zx, zy, fx, fy;
          for (const auto& a : speed[{fam, f}]) {
            x.push_back(shift(a.Lx, fam));
            y.push_back(a.value.mean);
            const double e = std::isfinite(a.value.error) ? a.value.error : 0.0;
            l.push_back(a.value.mean - e);
            u.push_back(a.value.mean + e);
            if (a.value.mean == 0.0) {
              zx.push_back(x.back());
              zy.push_back(0.0);
            } else if (a.flagged > 0) {
              fx.push_back(x.back());
              fy.push_back(y.back());
            }
          }
          Marker m = fam_marker[fam];
          m.color = c;
          ErrorBarStyle eb;
          eb.color = c;
          p.error_bars(x, l, u, eb);
          p.line(x, y, Stroke(c, 0.5, fam == 0 ? Dash::solid : Dash::dashed));
          p.markers(x, y, m);
          Marker filled = m;
          filled.filled = true;
          p.markers(zx, zy, filled);
          p.markers(fx, fy, ring);
          any_ring = any_ring || !fx.empty();
          if (fam == 0 && !x.empty())
            legend.push_back({"F^*_{drag} = " + number_text(f), m, std::nullopt});
        }
      }
      p.draw_axes();
      legend.push_back(
          {"circles: \\nu fixed, squares: L_y fixed; filled: stuck", std::nullopt, std::nullopt});
      if (any_ring)
        legend.push_back({"ringed: a run stuck, creeping or not steady", ring, std::nullopt});
      p.legend(legend, Corner::top_right);
      PlotFrame::of(p, canvas, true, false).store(out.extra, "speed");
    }

    // (c) strip widths.
    {
      std::vector<double> vals;
      for (const auto* m : {&strip_yield, &strip_carried})
        for (const auto& [fam, as] : *m)
          for (const auto& a : as) {
            vals.push_back(a.value.mean + (std::isfinite(a.value.error) ? a.value.error : 0.0));
            vals.push_back(a.value.mean - (std::isfinite(a.value.error) ? a.value.error : 0.0));
          }
      auto [lo, hi] = range_of({&vals}, 0.0, 1.0);
      Panel p(canvas, area[2]);
      p.x_axis(lx_lo, lx_hi, Scale::log).y_axis(std::min(0.0, lo), hi * 1.5);
      p.x_ticks(lx_ticks).x_label("L_x / d").y_label("strip width w / d");
      p.fit_into(area[2]);
      std::vector<LegendEntry> legend;
      for (int fam = 0; fam < 2; ++fam)
        for (int which = 0; which < 2; ++which) {
          const auto& as = which == 0 ? strip_yield[fam] : strip_carried[fam];
          std::vector<double> x, y, l, u;
          for (const auto& a : as) {
            x.push_back(shift(a.Lx, fam));
            y.push_back(a.value.mean);
            const double e = std::isfinite(a.value.error) ? a.value.error : 0.0;
            l.push_back(a.value.mean - e);
            u.push_back(a.value.mean + e);
          }
          Marker m = fam_marker[fam];
          if (which == 1) m.color = colors::gray;
          ErrorBarStyle eb;
          eb.color = m.color;
          p.error_bars(x, l, u, eb);
          p.line(x, y, Stroke(m.color, 0.5, which == 0 ? Dash::solid : Dash::dashed));
          p.markers(x, y, m);
          if (fam == 0 && !x.empty())
            legend.push_back({which == 0 ? "w_Y = F_Y / (\\mu_b g \\rho L_x)"
                                         : "w = (\\Sigma m v_x / V) / (\\rho L_x), F^*_{drag} = " +
                                               number_text(f_top),
                              m, std::nullopt});
        }
      p.draw_axes();
      p.legend(legend, Corner::top_left);
      PlotFrame::of(p, canvas, true, false).store(out.extra, "strip");
    }

    out.files = figure_files(canvas);
    int searches = 0, steady_runs = 0;
    for (const Run& r : runs) (r.is_yield ? searches : steady_runs) += r.family == 0 || !r.base;
    out.summary = {{"yield_searches", searches}, {"steady_runs", steady_runs}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figbox.height",      "bottom.mu_b",      "bottom.g", "scene.N",
            "scene.aspect_ratio", "scene.size_ratio", "scene.D",  "scene.Delta",
            "scene.N_intruder",   "pack.seed"};
  }
};

}  // namespace

const pipeline::Stage& figbox_stage() {
  static const FigBoxStage stage;
  return stage;
}

}  // namespace granudrag::figures
