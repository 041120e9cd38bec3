// Fig. A.1: steady speed against drag force for two (open squares) and
// three (open circles) intruders at the same Delta and phi.
//
// Inputs: every `steady` point of figA1_three, and those points of
// fig2_delta whose Delta and phi equal the three-intruder runs' (the paper:
// Delta = 20d, phi = 0.80). Stuck runs are filled markers at V* = 0.
#include <cmath>

#include "figures/figures.h"
#include "figures/fv.h"

namespace granudrag::figures {

namespace {

using namespace render;

double value_of(const std::map<std::string, io::Value>& o, const io::Config& c,
                const std::string& key) {
  auto it = o.find(key);
  const io::Value& v = it != o.end() ? it->second : c.value(key);
  if (const double* d = std::get_if<double>(&v)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) return double(*i);
  return std::nan("");
}

class FigA1Stage final : public FigureStage {
 public:
  std::string name() const override { return "figA1"; }
  int version() const override { return 10; }
  std::string description() const override {
    return "Fig. A.1: V* against F*_drag for two and three intruders";
  }
  std::vector<std::string> upstream() const override { return {"steady"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<SweepPoint> three = experiment_points(config, {"figA1_three"}, "steady");
    std::vector<pipeline::StageInput> out;
    std::vector<std::pair<double, double>> wanted;  // (Delta, phi) of the three-intruder runs
    for (const auto& p : three) {
      wanted.emplace_back(value_of(p.overrides, config, "scene.Delta"),
                          value_of(p.overrides, config, "scene.phi"));
      out.push_back({p.name, "steady", p.overrides});
    }
    for (const auto& p : experiment_points(config, {"fig2_delta"}, "steady")) {
      if (value_of(p.overrides, config, "scene.N_intruder") != 2) continue;
      const std::pair<double, double> dp{value_of(p.overrides, config, "scene.Delta"),
                                         value_of(p.overrides, config, "scene.phi")};
      if (std::find(wanted.begin(), wanted.end(), dp) == wanted.end()) continue;
      out.push_back({p.name, "steady", p.overrides});
    }
    return out;
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    FvDefaults def{ctx.real("scene.Delta"), ctx.real("scene.phi"),
                   static_cast<int>(ctx.integer("scene.N_intruder"))};
    std::vector<SweepPoint> points;
    for (const auto& n : input_names(ctx)) points.push_back({n, "", {}});
    FvData data = collect_fv(ctx, points, def, [](int, int) { return Marker{}; });
    for (auto& s : data.series) {
      // The two-intruder series as in Fig. 2; "three, Delta = 20d" -> "three
      // intruders" (the caption gives Delta).
      s.marker = fv_series_marker(s.n_intruder, s.delta, s.phi, def);
      s.label = std::string(s.n_intruder == 3 ? "three" : "two") +
                " intruders, \\Delta = " + number_text(s.delta) + "d";
    }
    FigureOutput out;
    out.table = fv_table(data);
    Canvas canvas(page.width_in, ctx.real("figA1.height"), page.dpi);
    PlotFrame frame = draw_fv(canvas, canvas.bounds().inset(3.0), data, std::nullopt, FvAxes{});
    frame.store(out.extra, "fv");
    out.files = figure_files(canvas);
    out.summary = {{"points", data.points.size()}, {"series", data.series.size()}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figA1.height", "scene.Delta", "scene.phi", "scene.N_intruder"};
  }
};

}  // namespace

const pipeline::Stage& figA1_stage() {
  static const FigA1Stage stage;
  return stage;
}

}  // namespace granudrag::figures
