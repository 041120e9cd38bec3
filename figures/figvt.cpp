// V(t) of every point of Figs. 2 and A.1: a sheet of small panels, one
// column per series (in Fig. 2's order and styles), one row per force, so a
// reader sees how each plotted V was reached and which part of the run it
// averages.
//
// Inputs: for every `steady` point of fig2_delta, fig2_phi, fig2_single and
// figA1_three, its `drag` run (input "drag:<point>") and its `steady`
// artifact ("steady:<point>"). Drawn per panel: the lead intruder's speed
// averaged over fig_vt.windows equal windows of the run (a step line), the
// averaging window of the steady stage (from `transient` to the end) shaded,
// and V as a horizontal line over it. A stuck run is drawn in grey; a run
// without a steady V has its line dashed. Each panel has its own V range
// (0 to the largest window mean) and the run's own length: the panels show
// shapes, the table the numbers.
#include <algorithm>
#include <cmath>
#include <map>

#include "figures/figures.h"
#include "figures/fv.h"

namespace granudrag::figures {

namespace {

using namespace render;

const std::vector<std::string> kExperiments = {"fig2_delta", "fig2_phi", "fig2_single",
                                               "figA1_three"};

class FigVtStage final : public FigureStage {
 public:
  std::string name() const override { return "figvt"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "V(t) of every point of Figs. 2 and A.1, with the window each V averages";
  }
  std::vector<std::string> upstream() const override { return {"drag", "steady"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (const auto& p : experiment_points(config, kExperiments, "steady")) {
      out.push_back({"drag:" + p.name, "drag", p.overrides});
      out.push_back({"steady:" + p.name, "steady", p.overrides});
    }
    return out;
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const FvDefaults def{ctx.real("scene.Delta"), ctx.real("scene.phi"),
                         static_cast<int>(ctx.integer("scene.N_intruder"))};
    const int windows = static_cast<int>(ctx.integer("figvt.windows"));
    struct Run {
      int n;
      double delta, phi, force;
      std::vector<double> t_mid, v;  // window centres and mean speeds
      double duration, transient, V, V_error;
      bool stuck, steady;
    };
    // Series key as in Fig. 2 (N, Delta, phi); a point in two experiments once.
    using Key = std::tuple<int, double, double>;
    std::map<Key, std::map<double, Run>> series;
    for (const auto& name : input_names(ctx)) {
      if (name.rfind("steady:", 0) != 0) continue;
      const std::string point = name.substr(7);
      const ParsedPoint pp = point_of(ctx, name);
      const io::ArtifactData& st = ctx.input(name);
      const io::ArtifactData& dr = ctx.input("drag:" + point);
      Run r;
      r.n = static_cast<int>(pp.get("scene.N_intruder", def.n_intruder));
      r.delta = r.n > 1 ? pp.get("scene.Delta", def.delta) : std::nan("");
      r.phi = pp.get("scene.phi", def.phi);
      r.force = st.scalar("F_drag");
      r.duration = st.scalar("duration");
      r.transient = st.has("transient") ? st.scalar("transient") : 0.0;
      r.V = st.scalar("V");
      r.V_error = st.scalar("V_error");
      r.stuck = st.has_attribute("state") && st.attribute("state") == "stuck";
      r.steady = st.has_attribute("quality") && st.attribute("quality") == "steady";
      const auto& t = dr.f64("time");
      const auto& x = dr.f64("intruder_x");
      const std::size_t k = t.empty() ? 1 : x.size() / t.size();
      const std::size_t n = t.size();
      for (int w = 0; w < windows && n > 1; ++w) {
        const std::size_t a = (n - 1) * std::size_t(w) / std::size_t(windows);
        const std::size_t b = (n - 1) * std::size_t(w + 1) / std::size_t(windows);
        if (b <= a) continue;
        r.t_mid.push_back(0.5 * (t[a] + t[b]));
        r.v.push_back((x[b * k] - x[a * k]) / (t[b] - t[a]));
      }
      const Key key{r.n == 2 ? 0 : r.n == 3 ? 1 : 2, r.n > 1 ? r.delta : 0.0, r.phi};
      series[key].emplace(r.force, std::move(r));
    }

    FigureOutput out;
    Table& tab = out.table;
    tab.add("N_intruder", "1", "number of intruders");
    tab.add("Delta", "d", "spacing (NaN for one intruder)");
    tab.add("phi", "1", "packing fraction");
    tab.add("F_drag", "k_n d", "drag force on each intruder");
    tab.add("t", "sqrt(m/k_n)", "centre of the window");
    tab.add("V_window", "d/sqrt(m/k_n)", "the lead intruder's mean speed over the window");
    tab.add("in_average", "1", "1 if the window lies in the part the steady V averages");
    std::vector<double> forces;
    for (const auto& [key, runs] : series)
      for (const auto& [f, r] : runs) {
        forces.push_back(f);
        for (std::size_t i = 0; i < r.t_mid.size(); ++i)
          tab.row({double(r.n), r.delta, r.phi, f, r.t_mid[i], r.v[i],
                   r.t_mid[i] >= r.transient ? 1.0 : 0.0});
      }
    std::sort(forces.begin(), forces.end());
    forces.erase(std::unique(forces.begin(), forces.end()), forces.end());
    const int cols = int(series.size()), rows = int(forces.size());
    if (cols == 0 || rows == 0) throw std::invalid_argument("figvt: no steady points to draw");

    // Grid of small panels; column titles on top, forces on the left.
    const double W = ctx.real("figvt.width") * 72.0;
    const double left = 30.0, top = 18.0, gap = 3.0, bottom = 14.0;
    const double pw = (W - left - 3.0 - gap * (cols - 1)) / cols;
    const double ph = 0.62 * pw;
    const double H = top + rows * ph + (rows - 1) * gap + bottom;
    Canvas canvas(W / 72.0, H / 72.0, page.dpi);
    TextStyle title(5.5, HAlign::center, VAlign::bottom), side(5.5, HAlign::right, VAlign::middle);
    int c = 0;
    for (const auto& [key, runs] : series) {
      const auto& first = runs.begin()->second;
      const Marker m = fv_series_marker(first.n, first.delta, first.phi, def);
      const double x0 = left + c * (pw + gap);
      std::string label = first.n == 1   ? "one"
                          : first.n == 3 ? "three, \\Delta " + number_text(first.delta)
                                         : "\\Delta " + number_text(first.delta);
      if (first.n == 2 && first.phi != def.phi) label += ", \\varphi " + number_text(first.phi);
      canvas.text({x0 + 0.5 * pw, top - 2.0}, label, title);
      for (int rI = 0; rI < rows; ++rI) {
        const double y0 = top + rI * (ph + gap);
        const Rect frame{x0, y0, x0 + pw, y0 + ph};
        if (c == 0) {
          char ft[32];
          std::snprintf(ft, sizeof ft, "F %.3g", forces[std::size_t(rI)]);
          canvas.text({left - 2.0, y0 + 0.5 * ph}, ft, side);
        }
        const auto it = runs.find(forces[std::size_t(rI)]);
        if (it == runs.end()) continue;
        const Run& r = it->second;
        double vmax = 0.0;
        for (double v : r.v) vmax = std::max(vmax, v);
        vmax = std::max({vmax, r.V + r.V_error, 1e-6}) * 1.1;
        Panel p(canvas, frame);
        p.x_axis(0.0, std::max(r.duration, 1.0)).y_axis(0.0, vmax);
        const Vec2 s0 = p.map(std::clamp(r.transient, 0.0, r.duration), 0.0),
                   s1 = p.map(r.duration, vmax);
        canvas.fill_rect({s0.x, s1.y, s1.x, s0.y}, Color::hex(0xe8e8e8));
        const Color col = r.stuck ? colors::gray : m.color;
        // Step line of the window means.
        std::vector<double> sx, sy;
        for (std::size_t i = 0; i < r.v.size(); ++i) {
          const double half = 0.5 * r.duration / double(r.v.size());
          sx.push_back(r.t_mid[i] - half);
          sy.push_back(r.v[i]);
          sx.push_back(r.t_mid[i] + half);
          sy.push_back(r.v[i]);
        }
        p.line(sx, sy, Stroke(col, 0.6));
        if (!r.stuck) {
          const double lx[2] = {r.transient, r.duration}, ly[2] = {r.V, r.V};
          p.line(lx, ly, Stroke(colors::black, 0.5, r.steady ? Dash::solid : Dash::dashed));
        }
        canvas.stroke_rect(frame, Stroke(colors::black, 0.3));
      }
      ++c;
    }
    TextStyle note(5.5, HAlign::left, VAlign::bottom);
    canvas.text({3.0, H - 2.0},
                "each panel: V(t) over " + std::to_string(windows) +
                    " windows, 0 to its run's length; shaded: the part V averages; black: V "
                    "(dashed: not steady); grey: stuck",
                note);
    out.files = figure_files(canvas);
    out.summary = {{"columns", cols}, {"rows", rows}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figvt.width", "figvt.windows", "scene.Delta", "scene.phi", "scene.N_intruder"};
  }
};

}  // namespace

const pipeline::Stage& figvt_stage() {
  static const FigVtStage stage;
  return stage;
}

}  // namespace granudrag::figures
