// Fig. 8: sigma_xy of the two-term Airy function of paper Sec. 4,
// chi = (F_drag/pi) J (1 - vartheta) cos(vartheta), i.e. E = -F/(pi d),
// B1 = F/(pi d) and every other coefficient zero.
//
// Inputs: the `fit` artifact of the first stress_fields point (the field
// two_term/sigma_xy) and the `stress` artifact at that point (F_drag for
// sigma*, the geometry, and the colour scale). Drawn like Fig. 7(b): sigma*,
// window |x|, |y| <= fig8.half_size, contours at fig8.levels (the caption's
// levels, the same as Fig. 7(b)), and the colour scale of Fig. 7(b) --
// fig8.vmax or, when 0, robust_vmax() of the simulation's sigma*_xy -- so
// that the two figures compare colour for colour.
#include <cmath>

#include "figures/figures.h"
#include "figures/stress_figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

class Fig8Stage final : public StressFigureStage {
 public:
  Fig8Stage() : StressFigureStage(kNeedFit | kNeedStress) {}
  std::string name() const override { return "fig8"; }
  int version() const override { return 6; }
  std::string description() const override {
    return "Fig. 8: sigma_xy of the two-term Airy function (E = -F/(pi d), B1 = F/(pi d))";
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    PageStyle page = page_style(ctx);
    page.width_in = ctx.real("fig8.width");
    const StressArtifacts in = artifacts(ctx);
    const io::ArtifactData& st = *in.stress;
    const double unit = stress_unit(st), scale = 1.0 / unit;
    const double Delta = st.scalar("Delta"), D = st.scalar("D");
    const double half = ctx.real("fig8.half_size");
    const ScalarField two = crop(grid_field(*in.fit, "two_term/sigma_xy", scale), half, half);
    const auto& levels = ctx.real_list("fig8.levels");
    double vmax = ctx.real("fig8.vmax");
    if (!(vmax > 0)) vmax = robust_vmax(crop(symmetric_xy(st, scale), half, half), Delta, D);

    FigureOutput out;
    Table& t = out.table;
    t.add("x", "d", "grid node x (intruder centres at x = 0)");
    t.add("y", "d", "grid node y (intruder centres at y = +-Delta/2)");
    t.add("sigma_xy_two_term", "1",
          "sigma_xy of the two-term Airy function / (F_drag/(pi d)); NaN inside the intruders");
    for (int j = 0; j < two.ny; ++j)
      for (int i = 0; i < two.nx; ++i) t.row({two.x(i), two.y(j), two.at(i, j)});
    out.extra.put("levels/xy", levels, "1", "contour levels, sigma*_xy");
    out.extra.put_scalar("vmax/xy", vmax, "1", "colour scale: -vmax .. vmax");
    out.extra.put_scalar("sigma_unit", unit, "k_n", "F_drag/(pi d) used for sigma*");
    out.extra.set_attribute("point", in.point);

    FieldFigureSpec spec;
    spec.half_x = spec.half_y = half;
    spec.Delta = Delta;
    spec.D = D;
    spec.rows.push_back({{{two, levels, "", "xy_two_term", true}}, vmax, "\\sigma^*_{xy}", ""});
    out.files = draw_field_figure(page, spec, out.extra);
    out.summary = {{"vmax_xy", vmax}, {"sigma_unit", unit}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"fig8.width", "fig8.half_size", "fig8.levels", "fig8.vmax"};
  }
};

}  // namespace

const pipeline::Stage& fig8_stage() {
  static const Fig8Stage stage;
  return stage;
}

}  // namespace granudrag::figures
