// Fig. 2: steady speed V* against F*_drag for several Delta and phi, with
// the single-intruder drag law Eq. (4).
//
// Inputs: every `steady` point of the experiments fig2_delta, fig2_phi and
// fig2_single. Moving and creeping runs are open markers with +-1 standard
// error bars; stuck runs are filled markers at V* = 0 (log axes: filled down
// triangles on the bottom edge). The line is Eq. (4), F = F_Y + c V^2 with
// c from the equation, and F_Y from fig2.eq4_F_Y or, when that is 0, the
// single intruder's own yield force: the midpoint between its largest stuck
// force and its smallest moving one above it, when the sweep has both;
// otherwise the least-squares F_Y of its moving points (the mean of
// F - c V^2).
#include <cmath>

#include "figures/figures.h"
#include "figures/fv.h"

namespace granudrag::figures {

namespace {

using namespace render;

const std::vector<std::string> kExperiments = {"fig2_delta", "fig2_phi", "fig2_single"};

class Fig2Stage final : public FigureStage {
 public:
  std::string name() const override { return "fig2"; }
  int version() const override { return 6; }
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
    FvData data = collect_fv(ctx, points, def, [](int i, int n) {
      static const MarkerShape shapes[] = {MarkerShape::square, MarkerShape::circle,
                                           MarkerShape::triangle_up, MarkerShape::diamond,
                                           MarkerShape::triangle_down};
      Marker m;
      m.filled = false;
      m.size = 4.2;
      m.line_width = 0.7;
      if (n == 1) {
        m.color = colors::black;
        m.shape = MarkerShape::circle;
      } else {
        m.color = colors::series(i);
        m.shape = shapes[i % 5];
      }
      return m;
    });

    DragLaw law;
    law.phi = def.phi;
    law.D = ctx.real("scene.D");
    law.size_ratio = ctx.real("scene.size_ratio");
    law.intruder_density = ctx.real("scene.intruder_density");
    law.mean_mass = ctx.string("fig2.eq4_mass") == "mean";
    law.e_n = restitution(ctx.real("contact.k_n"), ctx.real("contact.eta_n"), 0.5);
    law.e_t = restitution(ctx.real("contact.k_t"), ctx.real("contact.eta_t"), 0.5);
    const double c = law.coefficient();

    FigureOutput out;
    out.table = fv_table(data);
    double F_Y = ctx.real("fig2.eq4_F_Y");
    std::string F_Y_source = "key fig2.eq4_F_Y";
    int n_fit = 0;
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
      }
    }
    if (!(F_Y > 0)) {
      double sum = 0.0;
      for (const auto& p : data.points)
        if (p.n_intruder == 1 && p.state != 0) {
          sum += p.force - c * p.v * p.v;
          ++n_fit;
        }
      F_Y = n_fit ? sum / n_fit : std::nan("");
      F_Y_source = "fit to " + std::to_string(n_fit) + " moving single-intruder point(s)";
    }
    double f_max = 0.0;
    for (const auto& p : data.points) f_max = std::max(f_max, p.force);
    std::optional<FvCurve> curve;
    if (std::isfinite(F_Y) && f_max > F_Y) {
      curve = drag_law_curve(law, F_Y, 1.2 * f_max);
      curve->label = "Eq. (4), one intruder";
      out.extra.put("eq4/F_drag", curve->F, "k_n d", "Eq. (4) line: drag force");
      out.extra.put("eq4/V", curve->V, "d/sqrt(m/k_n)", "Eq. (4) line: steady speed");
    }
    out.extra.put_scalar("eq4/F_Y", F_Y, "k_n d", "F_Y of the Eq. (4) line (" + F_Y_source + ")");
    out.extra.put_scalar("eq4/coefficient", c, "k_n d / (d/sqrt(m/k_n))^2", "c in F = F_Y + c V^2");
    out.extra.put_scalar("eq4/e_n", law.e_n, "1", "normal restitution (small-small pair)");
    out.extra.put_scalar("eq4/e_t", law.e_t, "1", "tangential restitution, same formula");
    out.extra.put_scalar("eq4/m", law.mass(), "m", "m in Mm/(M+m)");
    out.extra.set_attribute("eq4_F_Y_source", F_Y_source);

    Canvas canvas(page.width_in, ctx.real("fig2.height"), page.dpi);
    PlotFrame frame =
        draw_fv(canvas, canvas.bounds().inset(3.0), data, curve, ctx.string("fig2.axes") == "log");
    frame.store(out.extra, "fv");
    out.files = figure_files(canvas);
    out.summary = {{"points", data.points.size()},
                   {"series", data.series.size()},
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
            "contact.k_n",      "contact.eta_n",
            "contact.k_t",      "contact.eta_t"};
  }
};

}  // namespace

const pipeline::Stage& fig2_stage() {
  static const Fig2Stage stage;
  return stage;
}

}  // namespace granudrag::figures
