// Fig. 9: sigma*_yy on the upper intruder's surface, to show that it is
// larger on the outside (facing away from the other intruder) than on the
// inside, which makes the y force attractive (paper Sec. 4, last paragraph).
//
// Inputs: the `stress` artifact of the first stress_fields point
// (surface/upper/yy with its standard errors over seeds, rotated from the
// surface stresses of Fig. 5, the surface nodes surface/upper/{x,y},
// F_drag, Delta). The abscissa (fig9.angle):
//   polar    the polar angle theta of the surface node around the upper
//            intruder's centre, from +x (the drag direction)
//            counter-clockwise: outside is 0 < theta < pi, inside
//            -pi < theta < 0 (default);
//   bipolar  the bipolar angle vartheta of Fig. 5: outside is
//            |vartheta| < arccos(D/Delta).
// The inside is shaded. Dashed lines: the arc-length weighted means of
// sigma*_yy over each side (the ring is a circle, so the weight of a point is
// half the polar angle to its two neighbours), also in the artifact, with a
// band of +- their error bound: the node errors added linearly with the same
// weights (neighbouring nodes share contacts through the 1 d kernel, so they
// are not independent; the bound assumes them fully correlated). The figure
// states the angle's definition and the lift on this intruder that the
// contact forces give (forces/lift, positive = attraction), the quantity the
// paper argues from this profile.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "figures/figures.h"
#include "figures/stress_figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

class Fig9Stage final : public StressFigureStage {
 public:
  Fig9Stage() : StressFigureStage(kNeedStress) {}
  std::string name() const override { return "fig9"; }
  int version() const override { return 7; }
  std::string description() const override {
    return "Fig. 9: sigma_yy on the upper intruder's surface, outside against inside";
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const double pi = std::numbers::pi;
    const PageStyle page = page_style(ctx);
    const StressArtifacts in = artifacts(ctx);
    const io::ArtifactData& st = *in.stress;
    const double unit = stress_unit(st);
    const double Delta = st.scalar("Delta"), D = st.scalar("D");
    const bool polar = ctx.string("fig9.angle") == "polar";
    const auto& vt = st.f64("surface/theta");
    const auto& rx = st.f64("surface/upper/x");
    const auto& ry = st.f64("surface/upper/y");
    const auto& yy = st.f64("surface/upper/yy");
    const bool has_err = st.has("surface/upper/yy_err");
    const std::size_t K = vt.size();

    // Rows in order of the drawn angle.
    struct Row {
      double polar, bipolar, s, e;
      bool outside;
      double weight = 0.0;
    };
    std::vector<Row> rows;
    for (std::size_t k = 0; k < K; ++k)
      rows.push_back({std::atan2(ry.at(k) - 0.5 * Delta, rx.at(k)), vt[k], yy.at(k) / unit,
                      has_err ? st.f64("surface/upper/yy_err").at(k) / unit : 0.0,
                      ry.at(k) > 0.5 * Delta});
    // Arc-length weights from the polar angles (periodic neighbours).
    std::vector<std::size_t> by_polar(K);
    std::iota(by_polar.begin(), by_polar.end(), 0);
    std::sort(by_polar.begin(), by_polar.end(),
              [&](std::size_t a, std::size_t b) { return rows[a].polar < rows[b].polar; });
    for (std::size_t q = 0; q < K; ++q) {
      const double prev = rows[by_polar[(q + K - 1) % K]].polar - (q == 0 ? 2 * pi : 0.0);
      const double next = rows[by_polar[(q + 1) % K]].polar + (q + 1 == K ? 2 * pi : 0.0);
      rows[by_polar[q]].weight = 0.5 * (next - prev);
    }
    std::sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
      return polar ? a.polar < b.polar : a.bipolar < b.bipolar;
    });
    double sw[2] = {0, 0}, sv[2] = {0, 0}, se[2] = {0, 0};
    for (const Row& r : rows) {
      sw[r.outside] += r.weight;
      sv[r.outside] += r.weight * r.s;
      se[r.outside] += r.weight * r.e;
    }
    const double mean_in = sw[0] > 0 ? sv[0] / sw[0] : std::nan("");
    const double mean_out = sw[1] > 0 ? sv[1] / sw[1] : std::nan("");
    const double mean_in_err = sw[0] > 0 ? se[0] / sw[0] : std::nan("");
    const double mean_out_err = sw[1] > 0 ? se[1] / sw[1] : std::nan("");

    FigureOutput out;
    Table& t = out.table;
    t.add("theta_polar", "1",
          "polar angle of the surface node around the upper intruder's centre (rad)");
    t.add("theta_bipolar", "1", "bipolar angle vartheta of the surface node (rad)");
    t.add("sigma_yy", "1", "sigma_yy / (F_drag/(pi d)) on the ring, compression positive");
    t.add("sigma_yy_err", "1", "its standard error over seeds");
    t.add("outside", "1", "1 on the side facing away from the other intruder (y > Delta/2)");
    t.add("weight", "1", "arc-length weight (polar angle) of the point in the side means");
    for (const Row& r : rows)
      t.row({r.polar, r.bipolar, r.s, r.e, r.outside ? 1.0 : 0.0, r.weight});
    out.extra.put_scalar("mean_outside", mean_out, "1", "arc-length mean of sigma*_yy outside");
    out.extra.put_scalar("mean_inside", mean_in, "1", "arc-length mean of sigma*_yy inside");
    out.extra.put_scalar("mean_outside_err", mean_out_err, "1",
                         "bound on its error: node errors added linearly with the same weights");
    out.extra.put_scalar("mean_inside_err", mean_in_err, "1",
                         "bound on its error: node errors added linearly with the same weights");
    const bool has_lift = st.has("forces/lift") && st.f64("forces/lift").size() >= 2;
    const double lift = has_lift ? st.f64("forces/lift")[1] : std::nan("");
    const double lift_err =
        has_lift && st.has("forces/lift_err") ? st.f64("forces/lift_err")[1] : std::nan("");
    out.extra.put_scalar("lift", lift, "k_n d",
                         "lift on the upper intruder from its contact forces (> 0 attractive)");
    out.extra.put_scalar("lift_err", lift_err, "k_n d", "its standard error over seeds");
    out.extra.put_scalar("sigma_unit", unit, "k_n", "F_drag/(pi d) used for sigma*");
    out.extra.set_attribute("angle", polar ? "polar" : "bipolar");
    out.extra.set_attribute("point", in.point);

    std::vector<double> x, v, lo, hi, all;
    for (const Row& r : rows) {
      x.push_back(polar ? r.polar : r.bipolar);
      v.push_back(r.s);
      lo.push_back(r.s - r.e);
      hi.push_back(r.s + r.e);
      all.push_back(r.s - r.e);
      all.push_back(r.s + r.e);
    }
    all.push_back(0.0);
    auto [y_lo, y_hi] = padded_range(all, 0.05);
    y_hi += 0.36 * (y_hi - y_lo);

    Canvas canvas(page.width_in, ctx.real("fig9.height"), page.dpi);
    Panel p(canvas, canvas.bounds());
    p.x_axis(-pi, pi).y_axis(y_lo, y_hi);
    p.x_ticks(pi_ticks()).x_label(polar ? "\\theta" : "\\vartheta").y_label("\\sigma^*_{yy}");
    p.fit_into(canvas.bounds().inset(3.0));
    // The inside: theta in (-pi, 0), or |vartheta| > arccos(D/Delta).
    const Color shade = Color::hex(0xececec);
    const double veq = std::acos(std::clamp(D / Delta, -1.0, 1.0));
    std::vector<std::pair<double, double>> inside;
    if (polar)
      inside = {{-pi, 0.0}};
    else
      inside = {{-pi, -veq}, {veq, pi}};
    for (const auto& [a, b] : inside) {
      const Vec2 q[4] = {p.map(a, y_lo), p.map(b, y_lo), p.map(b, y_hi), p.map(a, y_hi)};
      canvas.polygon(q, shade);
    }
    const double zx[2] = {-pi, pi}, zy[2] = {0.0, 0.0};
    p.line(zx, zy, Stroke(colors::gray, 0.4, Dash::dotted));
    // Side means as dashed lines over their sides.
    const Stroke mean_stroke(colors::black, 0.7, Dash::dashed);
    TextStyle ms(6.5, HAlign::left, VAlign::bottom);
    auto mean_line = [&](double a, double b, double m, double err, bool label) {
      if (!std::isfinite(m)) return;
      if (std::isfinite(err) && err > 0) {
        const Vec2 band[4] = {p.map(a, m - err), p.map(b, m - err), p.map(b, m + err),
                              p.map(a, m + err)};
        canvas.polygon(band, Color::hex(0x9e9e9e).with_alpha(0.35f));
      }
      const double mx[2] = {a, b}, my[2] = {m, m};
      p.line(mx, my, mean_stroke);
      if (!label) return;
      char text[64];
      std::snprintf(text, sizeof text, "mean %.3f \\pm %.3f", m, err);
      const Vec2 at = p.map(a, m + (std::isfinite(err) ? err : 0.0));
      canvas.text({at.x + 2.0, at.y - 1.0}, text, ms);
    };
    if (polar) {
      mean_line(-pi, 0.0, mean_in, mean_in_err, true);
      mean_line(0.0, pi, mean_out, mean_out_err, true);
    } else {
      mean_line(-pi, -veq, mean_in, mean_in_err, true);
      mean_line(veq, pi, mean_in, mean_in_err, false);
      mean_line(-veq, veq, mean_out, mean_out_err, true);
    }
    const Color col = colors::series(0);
    p.line(x, v, Stroke(col, 0.5));
    ErrorBarStyle eb;
    eb.color = col;
    eb.width = 0.5;
    eb.cap = 1.5;
    if (has_err) p.error_bars(x, lo, hi, eb);
    Marker m;
    m.shape = MarkerShape::circle;
    m.filled = false;
    m.size = 3.6;
    m.color = col;
    p.markers(x, v, m);
    // Side names at the top of the frame.
    TextStyle ts(7.0, HAlign::center, VAlign::top);
    const double name_y = y_hi - 0.03 * (y_hi - y_lo);
    if (polar) {
      p.text({-0.5 * pi, name_y}, "inside", ts);
      p.text({0.5 * pi, name_y}, "outside", ts);
    } else {
      p.text({0.0, name_y}, "outside", ts);
      p.text({-0.5 * (pi + veq), name_y}, "inside", ts);
      p.text({0.5 * (pi + veq), name_y}, "inside", ts);
    }
    // The angle's definition and the lift, in the corners where sigma_yy ~ 0.
    // Under the side names, in the head room above the data.
    TextStyle note(6.0, HAlign::left, VAlign::top);
    note.color = Color::hex(0x444444);
    const Rect fr = p.frame();
    const double note_y = p.map(0.0, name_y).y + 10.0;
    canvas.text({fr.x0 + 3.0, note_y},
                polar ? "\\theta: polar angle about the centre, from +x"
                      : "\\vartheta: the bipolar angle of Fig. 5",
                note);
    if (std::isfinite(lift)) {
      char text[128];
      std::snprintf(text, sizeof text, "lift (contacts): %+.1e \\pm %.0e k_n d, %s", lift, lift_err,
                    lift > 0 ? "attractive" : "repulsive");
      TextStyle ln = note;
      ln.halign = HAlign::right;
      canvas.text({fr.x1 - 3.0, note_y + 8.0}, text, ln);
    }
    p.draw_axes();
    PlotFrame::of(p, canvas, false, false).store(out.extra, "surface");
    out.files = figure_files(canvas);
    out.summary = {{"mean_outside", mean_out}, {"mean_inside", mean_in}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override { return {"fig9.height", "fig9.angle"}; }
};

}  // namespace

const pipeline::Stage& fig9_stage() {
  static const Fig9Stage stage;
  return stage;
}

}  // namespace granudrag::figures
