// Fig. 7: sigma_xx (a) and sigma_xy (b) of the simulation beside the Airy
// reconstruction with the fitted coefficients X (paper Eq. chi, Fig. 6).
//
// Inputs: the `fit` and `stress` artifacts of the first stress_fields point.
// Drawn in sigma* = sigma/(F_drag/(pi d)) -- the unit the caption's contour
// levels are in (our peak sigma*_xx is about 0.3 and sigma*_xy about 0.1, so
// 5e-2 and 3e-2 cut through the stressed zone; in k_n the peaks are ~1e-3,
// below every caption level but the smallest). The simulation's sigma_xy is
// the symmetric part (sigma_xy + sigma_yx)/2, which the fit also compares
// against. Window |x|, |y| <= fig7.half_size around the pair, true aspect
// ratio; diverging colour map from -vmax to vmax (zero white), vmax per row
// from fig7.vmax_xx / fig7.vmax_xy or, when 0, robust_vmax() of the
// simulation's field; the Airy panel shares its row's scale. Contours at
// fig7.levels_xx / fig7.levels_xy in the caption's styles (solid, dashed,
// dotted, dash-dot in list order).
#include <cmath>

#include "figures/figures.h"
#include "figures/stress_figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

class Fig7Stage final : public StressFigureStage {
 public:
  Fig7Stage() : StressFigureStage(kNeedFit | kNeedStress) {}
  std::string name() const override { return "fig7"; }
  int version() const override { return 6; }
  std::string description() const override {
    return "Fig. 7: sigma_xx and sigma_xy of the simulation and of the fitted Airy function";
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    PageStyle page = page_style(ctx);
    page.width_in = ctx.real("fig7.width");
    const StressArtifacts in = artifacts(ctx);
    const io::ArtifactData& st = *in.stress;
    const io::ArtifactData& fit = *in.fit;
    const double unit = stress_unit(st), scale = 1.0 / unit;
    const double Delta = st.scalar("Delta"), D = st.scalar("D");
    const double half = ctx.real("fig7.half_size");

    const ScalarField sim_xx = crop(grid_field(st, "field/sigma_xx", scale), half, half);
    const ScalarField sim_xy = crop(symmetric_xy(st, scale), half, half);
    const ScalarField airy_xx = crop(grid_field(fit, "airy/sigma_xx", scale), half, half);
    const ScalarField airy_xy = crop(grid_field(fit, "airy/sigma_xy", scale), half, half);
    const auto& levels_xx = ctx.real_list("fig7.levels_xx");
    const auto& levels_xy = ctx.real_list("fig7.levels_xy");
    double vmax_xx = ctx.real("fig7.vmax_xx"), vmax_xy = ctx.real("fig7.vmax_xy");
    if (!(vmax_xx > 0)) vmax_xx = robust_vmax(sim_xx, Delta, D);
    if (!(vmax_xy > 0)) vmax_xy = robust_vmax(sim_xy, Delta, D);

    FigureOutput out;
    Table& t = out.table;
    t.add("x", "d", "grid node x (intruder centres at x = 0)");
    t.add("y", "d", "grid node y (intruder centres at y = +-Delta/2)");
    t.add("sigma_xx_sim", "1", "simulation sigma_xx / (F_drag/(pi d)), compression positive");
    t.add("sigma_xx_airy", "1", "Airy sigma_xx of X / (F_drag/(pi d)); NaN inside the intruders");
    t.add("sigma_xy_sim", "1", "simulation (sigma_xy + sigma_yx)/2 / (F_drag/(pi d))");
    t.add("sigma_xy_airy", "1", "Airy sigma_xy of X / (F_drag/(pi d))");
    for (int j = 0; j < sim_xx.ny; ++j)
      for (int i = 0; i < sim_xx.nx; ++i)
        t.row({sim_xx.x(i), sim_xx.y(j), sim_xx.at(i, j), airy_xx.at(i, j), sim_xy.at(i, j),
               airy_xy.at(i, j)});
    out.extra.put("levels/xx", levels_xx, "1", "contour levels of panel (a), sigma*_xx");
    out.extra.put("levels/xy", levels_xy, "1", "contour levels of panel (b), sigma*_xy");
    out.extra.put_scalar("vmax/xx", vmax_xx, "1", "colour scale of row (a): -vmax .. vmax");
    out.extra.put_scalar("vmax/xy", vmax_xy, "1", "colour scale of row (b): -vmax .. vmax");
    out.extra.put_scalar("sigma_unit", unit, "k_n", "F_drag/(pi d) used for sigma*");
    out.extra.set_attribute("point", in.point);

    FieldFigureSpec spec;
    spec.half_x = spec.half_y = half;
    spec.Delta = Delta;
    spec.D = D;
    spec.column_titles = {"simulation", "Airy function"};
    spec.rows.push_back(
        {{{sim_xx, levels_xx, "(a)", "xx_sim"}, {airy_xx, levels_xx, "", "xx_airy", true}},
         vmax_xx,
         "\\sigma^*_{xx}",
         "(a)"});
    spec.rows.push_back(
        {{{sim_xy, levels_xy, "(b)", "xy_sim"}, {airy_xy, levels_xy, "", "xy_airy", true}},
         vmax_xy,
         "\\sigma^*_{xy}",
         "(b)"});
    out.files = draw_field_figure(page, spec, out.extra);
    out.summary = {{"vmax_xx", vmax_xx}, {"vmax_xy", vmax_xy}, {"sigma_unit", unit}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"fig7.width",     "fig7.half_size", "fig7.levels_xx",
            "fig7.levels_xy", "fig7.vmax_xx",   "fig7.vmax_xy"};
  }
};

}  // namespace

const pipeline::Stage& fig7_stage() {
  static const Fig7Stage stage;
  return stage;
}

}  // namespace granudrag::figures
