// Residual maps: where the fitted Airy function misses the simulated stress.
// Rows sigma*_xx, sigma*_xy, sigma*_yy (the last, which Fig. 7 leaves out);
// columns the simulation, the Airy function and simulation - Airy, all three
// of a row on the row's colour scale, so the residual's colour reads against
// the stress it is the error of.
//
// Inputs: as Fig. 7 (the `stress` and `fit` artifacts of the first
// stress_fields point). sigma* = sigma / (F_drag/(pi d)); the simulation's
// sigma_xy is the symmetric part; the window is figresid.half_size (the fit's
// region); the colour scale per row is robust_vmax() of the simulation's
// field; no contours (the residual's sign and size are the point). The page
// is figresid.width wide.
#include <cmath>

#include "figures/figures.h"
#include "figures/stress_figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

ScalarField difference(const ScalarField& a, const ScalarField& b) {
  ScalarField d = a;
  for (std::size_t i = 0; i < d.values.size(); ++i) d.values[i] = a.values[i] - b.values.at(i);
  return d;
}

class FigResidStage final : public StressFigureStage {
 public:
  FigResidStage() : StressFigureStage(kNeedFit | kNeedStress) {}
  std::string name() const override { return "figresid"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "sigma_xx, sigma_xy and sigma_yy: simulation, Airy fit and their difference";
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    PageStyle page = page_style(ctx);
    page.width_in = ctx.real("figresid.width");
    const StressArtifacts in = artifacts(ctx);
    const io::ArtifactData& st = *in.stress;
    const io::ArtifactData& fit = *in.fit;
    const double unit = stress_unit(st), scale = 1.0 / unit;
    const double Delta = st.scalar("Delta"), D = st.scalar("D");
    const double half = ctx.real("figresid.half_size");

    struct Component {
      const char* name;
      ScalarField sim, airy, residual;
      double vmax;
    };
    std::vector<Component> comps;
    for (const char* c : {"xx", "xy", "yy"}) {
      Component k;
      k.name = c;
      k.sim = crop(std::string(c) == "xy" ? symmetric_xy(st, scale)
                                          : grid_field(st, std::string("field/sigma_") + c, scale),
                   half, half);
      k.airy = crop(grid_field(fit, std::string("airy/sigma_") + c, scale), half, half);
      k.residual = difference(k.sim, k.airy);
      k.vmax = robust_vmax(k.sim, Delta, D);
      comps.push_back(std::move(k));
    }

    FigureOutput out;
    Table& t = out.table;
    t.add("x", "d", "grid node x (intruder centres at x = 0)");
    t.add("y", "d", "grid node y (intruder centres at y = +-Delta/2)");
    for (const auto& k : comps) {
      const std::string c = k.name;
      t.add("sigma_" + c + "_sim", "1", "simulation sigma_" + c + " / (F_drag/(pi d))");
      t.add("sigma_" + c + "_airy", "1", "Airy sigma_" + c + " / (F_drag/(pi d)); NaN inside");
      t.add("sigma_" + c + "_residual", "1", "simulation - Airy");
      out.extra.put_scalar("vmax/" + c, k.vmax, "1", "colour scale of the row: -vmax .. vmax");
    }
    const ScalarField& g = comps.front().sim;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        std::vector<double> row{g.x(i), g.y(j)};
        for (const auto& k : comps)
          for (const ScalarField* f : {&k.sim, &k.airy, &k.residual}) row.push_back(f->at(i, j));
        auto& cols = t;  // one row, column order as added
        for (std::size_t c = 0; c < row.size(); ++c)
          cols[cols.columns()[c].name].values.push_back(row[c]);
      }
    out.extra.put_scalar("sigma_unit", unit, "k_n", "F_drag/(pi d) used for sigma*");
    out.extra.set_attribute("point", in.point);

    FieldFigureSpec spec;
    spec.half_x = spec.half_y = half;
    spec.Delta = Delta;
    spec.D = D;
    spec.column_titles = {"simulation", "Airy function", "simulation - Airy"};
    const char* tags[3] = {"(a)", "(b)", "(c)"};
    for (std::size_t r = 0; r < comps.size(); ++r) {
      const auto& k = comps[r];
      const std::string c = k.name;
      spec.rows.push_back({{{k.sim, {}, tags[r], c + "_sim"},
                            {k.airy, {}, "", c + "_airy", true},
                            {k.residual, {}, "", c + "_residual"}},
                           k.vmax,
                           "\\sigma^*_{" + c + "}",
                           ""});
    }
    out.files = draw_field_figure(page, spec, out.extra);
    out.summary = {
        {"vmax_xx", comps[0].vmax}, {"vmax_xy", comps[1].vmax}, {"vmax_yy", comps[2].vmax}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figresid.half_size", "figresid.width"};
  }
};

}  // namespace

const pipeline::Stage& figresid_stage() {
  static const FigResidStage stage;
  return stage;
}

}  // namespace granudrag::figures
