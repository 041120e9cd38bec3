// F_Y against the spacing Delta: the paper's Sec. 3.1 says the yield force
// is "almost unchanged" with Delta and shows it only through Fig. 2.
//
// Inputs: every `yield` point of yield_delta (one search per Delta, at the
// base mu_b) and, when the config has it, of yield_seeds (the same search on
// other packings at one Delta), drawn as small grey points beside their
// Delta: the spread a packing gives, against which a change with Delta has
// to be read. Each point is the bracket midpoint with the bracket [F_lo,
// F_hi] as a capped bar; a dashed line marks the paper's F_Y ~ 1.8e-2 at
// mu_b = 0.2 (Sec. 3.1), drawn only when the searches are at mu_b = 0.2.
#include <algorithm>
#include <cmath>

#include "figures/figure_stage.h"
#include "figures/figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

constexpr double kPaperYield = 1.8e-2;  // k_n d at mu_b = 0.2 (Sec. 3.1)

class FigFydStage final : public FigureStage {
 public:
  std::string name() const override { return "figfyd"; }
  int version() const override { return 3; }
  std::string description() const override {
    return "F_Y against Delta (one search per Delta), with the spread over packings";
  }
  std::vector<std::string> upstream() const override { return {"yield"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (const auto& p : experiment_points(config, {"yield_delta", "yield_seeds"}, "yield"))
      out.push_back({p.name, "yield", p.overrides});
    return out;
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const double base_seed = double(ctx.integer("pack.seed"));
    struct Row {
      double delta, seed, F_Y, F_lo, F_hi;
      bool spread;
    };
    std::vector<Row> rows;
    for (const auto& n : input_names(ctx)) {
      const ParsedPoint p = point_of(ctx, n);
      const double seed = p.get("pack.seed", base_seed);
      const bool spread = p.experiment == "yield_seeds";
      if (spread && seed == base_seed) continue;  // the yield_delta search itself
      const io::ArtifactData& y = ctx.input(n);
      rows.push_back({p.get("scene.Delta", ctx.real("scene.Delta")), seed, y.scalar("F_Y"),
                      y.scalar("F_lo"), y.scalar("F_hi"), spread});
    }
    std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
      return std::tie(a.spread, a.delta, a.seed) < std::tie(b.spread, b.delta, b.seed);
    });

    FigureOutput out;
    Table& t = out.table;
    t.add("Delta", "d", "intruder spacing");
    t.add("pack_seed", "1", "packing of the search");
    t.add("F_Y", "k_n d", "midpoint of the bracket (NaN if not bracketed)");
    t.add("F_lo", "k_n d", "largest force at which the pair was stuck");
    t.add("F_hi", "k_n d", "smallest force at which it moved");
    t.add("spread", "1", "1: the same search on another packing (yield_seeds, grey)");
    for (const auto& r : rows)
      t.row({r.delta, r.seed, r.F_Y, r.F_lo, r.F_hi, r.spread ? 1.0 : 0.0});

    double d_lo = INFINITY, d_hi = -INFINITY, f_lo = INFINITY, f_hi = -INFINITY;
    for (const auto& r : rows) {
      d_lo = std::min(d_lo, r.delta);
      d_hi = std::max(d_hi, r.delta);
      for (double f : {r.F_lo, r.F_hi})
        if (std::isfinite(f) && f > 0) {
          f_lo = std::min(f_lo, f);
          f_hi = std::max(f_hi, f);
        }
    }
    const bool paper_line = ctx.real("bottom.mu_b") == 0.2;
    if (paper_line) {
      f_lo = std::min(f_lo, kPaperYield);
      f_hi = std::max(f_hi, kPaperYield);
    }
    if (!std::isfinite(d_lo)) {
      d_lo = 10.0;
      d_hi = 30.0;
    }
    if (!std::isfinite(f_lo)) {
      f_lo = 0.0;
      f_hi = 0.04;
    }
    const double dpad = std::max(0.1 * (d_hi - d_lo), 2.0);
    const double fpad = 0.3 * std::max(f_hi - f_lo, 0.1 * f_hi);
    Canvas canvas(page.width_in, ctx.real("figfyd.height"), page.dpi);
    Panel p(canvas, canvas.bounds());
    p.x_axis(std::max(0.0, d_lo - dpad), d_hi + dpad)
        .y_axis(std::max(0.0, f_lo - fpad), f_hi + 2.0 * fpad)
        .x_label("\\Delta/d")
        .y_label("F^*_Y");
    p.fit_into(canvas.bounds().inset(3.0));
    const Stroke dashed(colors::black, 0.7, Dash::dashed);
    if (paper_line) {
      const double lx[2] = {p.x_lo(), p.x_hi()}, ly[2] = {kPaperYield, kPaperYield};
      p.line(lx, ly, dashed);
      out.curves.add("Delta", "d", "ends of the drawn line").values = {lx[0], lx[1]};
      out.curves.add("F_Y_paper", "k_n d", "the paper's F_Y = 1.8e-2 at mu_b = 0.2 (Sec. 3.1)")
          .values = {ly[0], ly[1]};
    }
    Marker m;
    m.shape = MarkerShape::circle;
    m.filled = false;
    m.size = 4.5;
    m.line_width = 0.7;
    m.color = colors::blue;
    Marker seed = m;
    seed.filled = true;
    seed.size = 3.0;
    seed.color = colors::gray;
    std::vector<double> x, y, lo, hi, sx, sy, slo, shi;
    int k = 0;
    for (const auto& r : rows) {
      if (!std::isfinite(r.F_Y)) continue;
      if (r.spread) {
        sx.push_back(r.delta + 0.4 * double(++k));
        sy.push_back(r.F_Y);
        slo.push_back(r.F_lo);
        shi.push_back(r.F_hi);
      } else {
        x.push_back(r.delta);
        y.push_back(r.F_Y);
        lo.push_back(r.F_lo);
        hi.push_back(r.F_hi);
      }
    }
    ErrorBarStyle eb;
    eb.color = m.color;
    eb.width = 0.6;
    eb.cap = 3.0;
    p.error_bars(x, lo, hi, eb);
    p.markers(x, y, m);
    ErrorBarStyle sb = eb;
    sb.color = colors::gray;
    p.error_bars(sx, slo, shi, sb);
    p.markers(sx, sy, seed);
    p.draw_axes();
    char mu[64];
    std::snprintf(mu, sizeof mu, "one search per \\Delta, \\mu_b = %g", ctx.real("bottom.mu_b"));
    std::vector<LegendEntry> legend = {{mu, m, std::nullopt}};
    if (!sx.empty())
      legend.push_back({"the same search on " + std::to_string(sx.size()) + " other packings", seed,
                        std::nullopt});
    if (paper_line) legend.push_back({"paper: F_Y ≃ 1.8\\times10^{-2}", std::nullopt, dashed});
    legend.push_back({"bar: largest stuck to smallest moving F", std::nullopt, std::nullopt});
    p.legend(legend, Corner::top_left);
    PlotFrame::of(p, canvas, false, false).store(out.extra, "fyd");
    out.files = figure_files(canvas);
    out.summary = {{"searches", x.size()}, {"packings", sx.size()}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figfyd.height", "scene.Delta", "bottom.mu_b", "pack.seed"};
  }
};

}  // namespace

const pipeline::Stage& figfyd_stage() {
  static const FigFydStage stage;
  return stage;
}

}  // namespace granudrag::figures
