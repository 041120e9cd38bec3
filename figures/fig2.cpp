// Fig. 2: steady speed V* against F*_drag, in two panels: (a) the spacing
// Delta at the base phi, with the single intruder and Eq. (4); (b) the
// packing fraction phi at the base Delta (its base-phi series is the same
// data as (a)'s). Both panels share the force axis, which spans the data
// with a margin (no empty band from F = 0). Each series has one style fixed
// by what it is (fv_series_marker), the same in every profile and in
// Fig. A.1.
//
// Inputs: every `steady` point of fig2_delta, fig2_phi and fig2_single.
// Moving and creeping runs are open markers with +-1 standard error bars
// (most are smaller than the marker, which the legend says); a moving run
// without a steady V has a dot inside; stuck runs are filled markers at
// V* = 0. The line is Eq. (4), F = F_Y + c V^2 with c from the equation and
// m the small-disk mass (or the mean disk mass, fig2.eq4_mass), drawn with
// F_Y from fig2.eq4_F_Y or, when that is 0, from the single intruder's own
// bracket: the midpoint between its largest stuck force and its smallest
// moving force above it. Without such a bracket no line is drawn: a fitted
// F_Y would put the line through the points it is meant to be judged by.
// The legend states F_Y and the mass convention.
#include <cmath>

#include "dem/params.h"
#include "figures/figures.h"
#include "figures/fv.h"

namespace granudrag::figures {

namespace {

using namespace render;

const std::vector<std::string> kExperiments = {"fig2_delta", "fig2_phi", "fig2_single"};

class Fig2Stage final : public FigureStage {
 public:
  std::string name() const override { return "fig2"; }
  int version() const override { return 16; }
  std::string description() const override {
    return "Fig. 2: V* against F*_drag for several Delta and phi, Eq. (4) for one intruder";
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
    FvDefaults def{ctx.real("scene.Delta"), ctx.real("scene.phi"),
                   static_cast<int>(ctx.integer("scene.N_intruder"))};
    std::vector<SweepPoint> points;
    for (const auto& n : input_names(ctx)) points.push_back({n, "", {}});
    FvData data = collect_fv(ctx, points, def, [](int, int) { return Marker{}; });
    for (auto& ser : data.series)
      ser.marker = fv_series_marker(ser.n_intruder, ser.delta, ser.phi, def);

    DragLaw law;
    law.phi = def.phi;
    law.D = ctx.real("scene.D");
    law.size_ratio = ctx.real("scene.size_ratio");
    law.intruder_density = ctx.real("scene.intruder_density");
    law.mean_mass = ctx.string("fig2.eq4_mass") == "mean";
    dem::ContactParams contact;  // what e_n and e_t depend on (not mu)
    contact.law = dem::contact_law_named(ctx.string("contact.law"));
    contact.kn = ctx.real("contact.k_n");
    contact.kt = ctx.real("contact.k_t");
    contact.eta_n = ctx.real("contact.eta_n");
    contact.eta_t = ctx.real("contact.eta_t");
    law.e_n = dem::normal_restitution(contact, 0.5);
    law.e_t = dem::tangential_restitution(contact, 0.5);
    const double c = law.coefficient();

    FigureOutput out;
    out.table = fv_table(data);
    double F_Y = ctx.real("fig2.eq4_F_Y");
    std::string F_Y_source = "key fig2.eq4_F_Y", F_Y_note = "set by fig2.eq4_F_Y";
    if (!(F_Y > 0)) {
      double stuck = -INFINITY, moving = INFINITY;
      for (const auto& p : data.points)
        if (p.n_intruder == 1 && p.state == 0) stuck = std::max(stuck, p.force);
      for (const auto& p : data.points)
        if (p.n_intruder == 1 && p.state != 0 && p.force > stuck)
          moving = std::min(moving, p.force);
      if (std::isfinite(stuck) && std::isfinite(moving)) {
        F_Y = 0.5 * (stuck + moving);
        F_Y_source =
            "single intruder's bracket (" + number_text(stuck) + ", " + number_text(moving) + "]";
        F_Y_note = "bracket";
      } else {
        F_Y = std::nan("");
        F_Y_source = "none: the single intruder has no stuck-to-moving bracket, no line drawn";
      }
    }
    double f_max = 0.0;
    for (const auto& p : data.points) f_max = std::max(f_max, p.force);
    std::optional<FvCurve> curve;
    std::string eq4_text;
    if (std::isfinite(F_Y) && f_max > F_Y) {
      curve = drag_law_curve(law, F_Y, 1.2 * f_max);
      char fy[64];
      std::snprintf(fy, sizeof fy, "%.3g", F_Y);
      curve->label = "Eq. (4), one intruder";
      eq4_text = std::string("Eq. (4): F_Y = ") + fy + " (" + F_Y_note +
                 "), m: " + (law.mean_mass ? "mean disk" : "small disk");
      out.extra.put("eq4/F_drag", curve->F, "k_n d", "Eq. (4) line: drag force");
      out.extra.put("eq4/V", curve->V, "d/sqrt(m/k_n)", "Eq. (4) line: steady speed");
      out.curves.add("F_drag", "k_n d", "drag force of the Eq. (4) line").values = curve->F;
      out.curves
          .add("V_eq4", "d/sqrt(m/k_n)",
               "Eq. (4) for one intruder, F = F_Y + c V^2, F_Y = " + number_text(F_Y) + " (" +
                   F_Y_source + ")")
          .values = curve->V;
    }
    out.extra.put_scalar("eq4/F_Y", F_Y, "k_n d", "F_Y of the Eq. (4) line (" + F_Y_source + ")");
    out.extra.put_scalar("eq4/coefficient", c, "k_n d / (d/sqrt(m/k_n))^2", "c in F = F_Y + c V^2");
    out.extra.put_scalar("eq4/e_n", law.e_n, "1", "normal restitution (small-small pair)");
    out.extra.put_scalar("eq4/e_t", law.e_t, "1", "tangential restitution, same formula");
    out.extra.put_scalar("eq4/m", law.mass(), "m", "m in Mm/(M+m)");
    out.extra.set_attribute("eq4_F_Y_source", F_Y_source);

    // (a): every Delta at the base phi, and the single intruder; (b): every
    // phi at the base Delta. Series of neither kind (none in the paper's
    // sweeps) are drawn in (a).
    auto in_b = [&](const FvSeries& ser) { return ser.n_intruder == 2 && ser.delta == def.delta; };
    auto in_a = [&](const FvSeries& ser) {
      return ser.n_intruder == 1 || ser.phi == def.phi || !in_b(ser);
    };
    FvData a = fv_subset(data, in_a), b = fv_subset(data, in_b);
    {  // (b) in order of phi
      std::vector<int> order(b.series.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
      std::stable_sort(order.begin(), order.end(),
                       [&](int x, int y) { return b.series[x].phi < b.series[y].phi; });
      std::vector<int> rank(order.size());
      std::vector<FvSeries> sorted;
      for (std::size_t r = 0; r < order.size(); ++r) {
        rank[std::size_t(order[r])] = int(r);
        sorted.push_back(b.series[std::size_t(order[r])]);
      }
      b.series = sorted;
      for (auto& p : b.points) p.series = rank[std::size_t(p.series)];
    }
    const bool two_panels = b.series.size() > 1;
    for (auto& ser : a.series)
      if (ser.n_intruder == 2)
        ser.label = "\\Delta = " + number_text(ser.delta) + "d" +
                    (ser.phi != def.phi ? ", \\varphi = " + fv_phi_text(ser.phi) : "");
    for (auto& ser : b.series) ser.label = "\\varphi = " + fv_phi_text(ser.phi);

    const bool log = ctx.string("fig2.axes") == "log";
    FvAxes axes = fv_axes_for({&a, &b}, curve);
    axes.log = log;
    Canvas canvas(page.width_in, ctx.real("fig2.height"), page.dpi);
    const Rect all = canvas.bounds().inset(3.0);
    if (two_panels) {
      const double mid = all.y0 + 0.5 * all.height();
      FvAxes axes_a = axes, axes_b = axes;
      axes_a.state_keys = false;  // (b) explains the markings for both
      axes_b.notes = {"bars: \\pm1 s.e., mostly inside the markers"};
      axes_a.tag = "(a) \\varphi = " + fv_phi_text(def.phi);
      axes_a.subtitle = eq4_text;
      axes_b.tag = "(b) \\Delta = " + number_text(def.delta) + "d";
      PlotFrame fa = draw_fv(canvas, {all.x0, all.y0, all.x1, mid - 2.0}, a, curve, axes_a);
      PlotFrame fb = draw_fv(canvas, {all.x0, mid + 2.0, all.x1, all.y1}, b, std::nullopt, axes_b);
      fa.store(out.extra, "fv");
      fb.store(out.extra, "fv_phi");
    } else {
      axes.notes = {"bars: \\pm1 s.e., mostly inside the markers"};
      if (!eq4_text.empty()) axes.notes.push_back(eq4_text);
      draw_fv(canvas, all, data, curve, axes).store(out.extra, "fv");
    }
    out.files = figure_files(canvas);
    out.summary = {{"points", data.points.size()},
                   {"series", data.series.size()},
                   {"panels", two_panels ? 2 : 1},
                   {"eq4_F_Y", F_Y},
                   {"eq4_coefficient", c}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"fig2.height",      "fig2.axes",
            "fig2.eq4_mass",    "fig2.eq4_F_Y",
            "scene.Delta",      "scene.phi",
            "scene.N_intruder", "scene.D",
            "scene.size_ratio", "scene.intruder_density",
            "contact.law",      "contact.k_n",
            "contact.eta_n",    "contact.k_t",
            "contact.eta_t"};
  }
};

}  // namespace

const pipeline::Stage& fig2_stage() {
  static const Fig2Stage stage;
  return stage;
}

}  // namespace granudrag::figures
