// Fig. 5: sigma*_rho rho, sigma*_rho vartheta and sigma*_vartheta vartheta on
// the upper intruder's surface against the bipolar angle vartheta, sigma* =
// sigma/(F_drag/(pi d)).
//
// Inputs: the `stress` artifact of the first stress_fields point (the surface
// stresses surface/upper/{rr,rt,tt} at the K nodes with their standard errors
// over seeds, F_drag: rr and rt from the contact tractions on the intruder,
// tt from the bulk field 0.5 d outside over its material fraction) and the
// `fit` artifact at that point (the order-8 Fourier coefficients
// fourier/{rr,rt,tt}_{c,s} the Airy fit used). Marks: the node values with
// +-1 standard error bars (none for one seed), every other node so the
// lines stay visible (the table has every node); lines, drawn on top: the series
// c_0/2 + sum_n (c_n cos n vartheta + s_n sin n vartheta) on a fine grid.
// vartheta = 0 is the outer pole of the upper intruder (the point farthest
// from the other intruder), +-pi the inner one, vartheta > 0 the front (+x).
#include <cmath>
#include <numbers>

#include "figures/figures.h"
#include "figures/stress_figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

const char* const kComp[3] = {"rr", "rt", "tt"};
const char* const kLabel[3] = {"\\sigma^*_{\\varrho\\varrho}", "\\sigma^*_{\\varrho\\vartheta}",
                               "\\sigma^*_{\\vartheta\\vartheta}"};

double series_value(const std::vector<double>& c, const std::vector<double>& s, double t) {
  double v = 0.5 * c.at(0);
  for (std::size_t n = 1; n < c.size(); ++n)
    v += c[n] * std::cos(double(n) * t) + (n < s.size() ? s[n] * std::sin(double(n) * t) : 0.0);
  return v;
}

class Fig5Stage final : public StressFigureStage {
 public:
  Fig5Stage() : StressFigureStage(kNeedFit | kNeedStress) {}
  std::string name() const override { return "fig5"; }
  int version() const override { return 6; }
  std::string description() const override {
    return "Fig. 5: surface stresses of the upper intruder against vartheta with their order-8 "
           "Fourier series";
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const StressArtifacts in = artifacts(ctx);
    const io::ArtifactData& st = *in.stress;
    const io::ArtifactData& fit = *in.fit;
    const double unit = stress_unit(st), scale = 1.0 / unit;
    const auto& theta = st.f64("surface/theta");
    const std::size_t K = theta.size();

    FigureOutput out;
    Table& t = out.table;
    t.add("theta", "1", "bipolar angle vartheta of the surface point (rad)");
    std::vector<double> v[3], e[3], fs[3];
    std::vector<double> c[3], s[3];
    for (int q = 0; q < 3; ++q) {
      const std::string comp = kComp[q];
      c[q] = fit.f64("fourier/" + comp + "_c");
      s[q] = fit.f64("fourier/" + comp + "_s");
      for (double& x : c[q]) x *= scale;
      for (double& x : s[q]) x *= scale;
      const auto& raw = st.f64("surface/upper/" + comp);
      const std::string err_name = "surface/upper/" + comp + "_err";
      for (std::size_t k = 0; k < K; ++k) {
        v[q].push_back(raw.at(k) * scale);
        e[q].push_back(st.has(err_name) ? st.f64(err_name).at(k) * scale : 0.0);
        fs[q].push_back(series_value(c[q], s[q], theta[k]));
      }
      t.add("sigma_" + comp, "1", "simulation sigma_" + comp + " / (F_drag/(pi d))");
      t.add("sigma_" + comp + "_err", "1", "its standard error over seeds");
      t.add("series_" + comp, "1", "order-8 Fourier series of sigma*_" + comp + " at theta");
    }
    for (std::size_t k = 0; k < K; ++k) {
      t["theta"].values.push_back(theta[k]);
      for (int q = 0; q < 3; ++q) {
        const std::string comp = kComp[q];
        t["sigma_" + comp].values.push_back(v[q][k]);
        t["sigma_" + comp + "_err"].values.push_back(e[q][k]);
        t["series_" + comp].values.push_back(fs[q][k]);
      }
    }

    // Lines on a fine grid.
    const int n_line = 361;
    std::vector<double> lt(n_line), lv[3];
    for (int k = 0; k < n_line; ++k) {
      lt[k] = -std::numbers::pi + 2.0 * std::numbers::pi * k / (n_line - 1);
      for (int q = 0; q < 3; ++q) lv[q].push_back(series_value(c[q], s[q], lt[k]));
    }
    out.extra.put("series/theta", lt, "1", "vartheta of the drawn Fourier-series lines");
    for (int q = 0; q < 3; ++q)
      out.extra.put(std::string("series/") + kComp[q], lv[q], "1",
                    std::string("order-8 series of sigma*_") + kComp[q]);
    out.extra.put_scalar("sigma_unit", unit, "k_n", "F_drag/(pi d) used for sigma*");
    out.extra.set_attribute("point", in.point);
    out.curves.add("theta", "1", "vartheta of the drawn Fourier-series lines").values = lt;
    for (int q = 0; q < 3; ++q)
      out.curves
          .add(std::string("series_") + kComp[q], "1",
               std::string("order-8 Fourier series of sigma*_") + kComp[q] + " (Eq. (8) fit)")
          .values = lv[q];

    // y range: data, bars and lines, with head room for the legend.
    std::vector<double> all;
    for (int q = 0; q < 3; ++q) {
      for (std::size_t k = 0; k < K; ++k) {
        all.push_back(v[q][k] - e[q][k]);
        all.push_back(v[q][k] + e[q][k]);
      }
      all.insert(all.end(), lv[q].begin(), lv[q].end());
    }
    auto [lo, hi] = padded_range(all, 0.05);
    hi += 0.15 * (hi - lo);

    Canvas canvas(page.width_in, ctx.real("fig5.height"), page.dpi);
    Panel p(canvas, canvas.bounds());
    p.x_axis(-std::numbers::pi, std::numbers::pi).y_axis(lo, hi);
    p.x_ticks(pi_ticks()).x_label("\\vartheta").y_label("\\sigma^*");
    p.fit_into(canvas.bounds().inset(3.0));
    const double zero_x[2] = {-std::numbers::pi, std::numbers::pi}, zero_y[2] = {0.0, 0.0};
    p.line(zero_x, zero_y, Stroke(colors::gray, 0.4, Dash::dotted));
    static const MarkerShape shapes[3] = {MarkerShape::circle, MarkerShape::square,
                                          MarkerShape::triangle_up};
    std::vector<LegendEntry> legend;
    // Every other node is marked; the lines go on top of all the marks.
    std::vector<double> theta_marked;
    for (std::size_t k = 0; k < K; k += 2) theta_marked.push_back(theta[k]);
    for (int q = 0; q < 3; ++q) {
      const Color col = colors::series(q);
      const Stroke line(col, 0.8);
      Marker m;
      m.shape = shapes[q];
      m.filled = false;
      m.size = 3.0;
      m.line_width = 0.6;
      m.color = col;
      std::vector<double> vm, blo, bhi;
      bool bars = false;
      for (std::size_t k = 0; k < K; k += 2) {
        vm.push_back(v[q][k]);
        blo.push_back(v[q][k] - e[q][k]);
        bhi.push_back(v[q][k] + e[q][k]);
        bars = bars || e[q][k] > 0;
      }
      ErrorBarStyle eb;
      eb.color = col;
      eb.width = 0.5;
      eb.cap = 1.5;
      if (bars) p.error_bars(theta_marked, blo, bhi, eb);
      p.markers(theta_marked, vm, m);
      legend.push_back({kLabel[q], m, line});
    }
    for (int q = 0; q < 3; ++q) p.line(lt, lv[q], Stroke(colors::series(q), 0.8));
    p.draw_axes();
    LegendStyle ls;
    ls.row_gap = 3.0;
    p.legend(legend, Corner::top_right, ls);
    TextStyle note(6.5, HAlign::left, VAlign::top);
    note.color = Color::hex(0x555555);
    const Rect fr = p.frame();
    double y = fr.y0 + 4.0;
    for (const char* line :
         {"marks: simulation (every other node, \\pm1 s.e.)", "lines: Fourier series, n \\leq 8",
          "\\sigma_{\\varrho\\varrho}, \\sigma_{\\varrho\\vartheta}: contact tractions; "
          "\\sigma_{\\vartheta\\vartheta}: bulk, 0.5d out",
          "\\vartheta = 0: outer pole, \\pm\\pi: inner; \\vartheta > 0: front"})
      y = canvas.text({fr.x0 + 4.0, y}, line, note).y1 + 1.0;
    PlotFrame::of(p, canvas, false, false).store(out.extra, "surface");
    out.files = figure_files(canvas);
    out.summary = {{"points", K}, {"sigma_unit", unit}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override { return {"fig5.height"}; }
};

}  // namespace

const pipeline::Stage& fig5_stage() {
  static const Fig5Stage stage;
  return stage;
}

}  // namespace granudrag::figures
