// Fig. 3: displacements of the disks over drag.snapshot_gap (50 t0) in the
// steady state, for each Delta in fig3.Delta at F_drag = fig3.force.
//
// Inputs: one `drag` run per Delta with drag.snapshot_pairs = 1 (its
// snapshots/x, snapshots/y pair, taken after the run reached its steady
// state). Each mobile disk is a thin segment (fig3.line_width) from its
// first position along its displacement u (minimum image across the
// periodic x), magnified by one factor for every panel (fig3.length_scale,
// or so that the 99th percentile of |u| is drawn 1.5 d long); colour = angle
// of u (colour wheel). The top row is the lab frame; the bottom row the
// intruders' frame, u - U with U the intruders' own displacement over the
// gap, where the band that moves with the pair (the plug) is at rest. A key
// right of the panels gives the magnification and a sample length. x is
// shifted so that the intruders sit at x = 0; the panels show |y| <=
// fig3.half_height.
#include <algorithm>
#include <cmath>

#include "figures/figure_stage.h"
#include "figures/figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

class Fig3Stage final : public FigureStage {
 public:
  std::string name() const override { return "fig3"; }
  int version() const override { return 6; }
  std::string description() const override {
    return "Fig. 3: displacement fields over 50 t0 for two Delta, in the lab and the intruders' "
           "frame (angle colour, magnified length)";
  }
  std::vector<std::string> upstream() const override { return {"drag"}; }

  static std::map<std::string, io::Value> overrides(double delta, double force) {
    return {
        {"scene.Delta", delta}, {"drag.force", force}, {"drag.snapshot_pairs", std::int64_t{1}}};
  }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (double delta : config.real_list("fig3.Delta")) {
      auto o = overrides(delta, config.real("fig3.force"));
      out.push_back({point_name("fig3", o), "drag", o});
    }
    return out;
  }

  struct PanelData {
    double delta, lx, ly, x_shift;
    std::vector<double> x0, y0, ux, uy;
    std::vector<Vec2> intruders;
    std::vector<double> intruder_r;
    double U_x = 0.0, U_y = 0.0;  // the intruders' mean displacement over the gap
    std::string stop_reason;
  };

  static PanelData panel_data(const io::ArtifactData& d, double delta) {
    PanelData p;
    p.delta = delta;
    p.lx = d.scalar("final_state/lx");
    p.ly = d.scalar("final_state/ly");
    const auto& kind = d.i64("final_state/kind");
    const auto& radius = d.f64("final_state/radius");
    const auto& sx = d.f64("snapshots/x");
    const auto& sy = d.f64("snapshots/y");
    const std::size_t n = d.dataset("snapshots/x").shape.at(1);
    if (kind.size() != n) throw std::runtime_error("fig3: snapshot and state sizes differ");
    // Centre on the intruders' mean x at the first snapshot (circular mean).
    p.x_shift = intruder_mean_x(sx, kind, p.lx);
    for (std::size_t i = 0; i < n; ++i) {
      const double x0 = wrap_periodic(sx[i] - p.x_shift, p.lx), y0 = sy[i];
      if (kind[i] == 2) {
        p.intruders.push_back({x0, y0});
        p.intruder_r.push_back(radius[i]);
        p.U_x += wrap_periodic(sx[n + i] - sx[i], p.lx);
        p.U_y += sy[n + i] - sy[i];
        continue;
      }
      if (kind[i] != 0) continue;
      p.x0.push_back(x0);
      p.y0.push_back(y0);
      p.ux.push_back(wrap_periodic(sx[n + i] - sx[i], p.lx));
      p.uy.push_back(sy[n + i] - sy[i]);
    }
    if (!p.intruders.empty()) {
      p.U_x /= double(p.intruders.size());
      p.U_y /= double(p.intruders.size());
    }
    p.stop_reason = d.has_attribute("stop_reason") ? d.attribute("stop_reason") : "";
    return p;
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    std::vector<PanelData> panels;
    for (double delta : ctx.real_list("fig3.Delta"))
      panels.push_back(panel_data(
          ctx.input(point_name("fig3", overrides(delta, ctx.real("fig3.force")))), delta));

    // Width scale shared by the panels.
    std::vector<double> lengths;
    for (const auto& p : panels)
      for (std::size_t i = 0; i < p.ux.size(); ++i) lengths.push_back(std::hypot(p.ux[i], p.uy[i]));
    double u99 = 0.0;
    if (!lengths.empty()) {
      std::vector<double> s = lengths;
      const std::size_t k = std::min(s.size() - 1, std::size_t(0.99 * double(s.size())));
      std::nth_element(s.begin(), s.begin() + std::ptrdiff_t(k), s.end());
      u99 = s[k];
    }
    const double line_w = ctx.real("fig3.line_width");
    // Displacements over 50 t0 are a fraction of a diameter: they are
    // magnified, by default so that the 99th percentile is drawn 1.5 d long
    // (about one large disk), and drawn thin so that a segment's direction
    // shows beside its colour.
    const double magnify = ctx.real("fig3.length_scale") > 0 ? ctx.real("fig3.length_scale")
                           : u99 > 0                         ? 1.5 / u99
                                                             : 1.0;

    FigureOutput out;
    Table& t = out.table;
    t.add("panel", "1", "panel index (fig3.Delta order)");
    t.add("Delta", "d", "intruder spacing of the panel");
    t.add("x0", "d", "first position x, shifted so that the intruders are at x = 0");
    t.add("y0", "d", "first position y");
    t.add("ux", "d", "displacement x over the snapshot gap (minimum image)");
    t.add("uy", "d", "displacement y");
    t.add("length", "d", "|u|");
    t.add("angle", "rad", "atan2(uy, ux), the colour");
    t.add("width", "pt", "line width drawn");
    t.add("ux_rel", "d", "displacement x in the intruders' frame, ux - U_x (bottom row)");
    t.add("uy_rel", "d", "displacement y in the intruders' frame, uy - U_y");
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const auto& p = panels[k];
      for (std::size_t i = 0; i < p.ux.size(); ++i) {
        const double len = std::hypot(p.ux[i], p.uy[i]);
        t.row({double(k), p.delta, p.x0[i], p.y0[i], p.ux[i], p.uy[i], len,
               std::atan2(p.uy[i], p.ux[i]), line_w, p.ux[i] - p.U_x, p.uy[i] - p.U_y});
      }
    }

    // Layout: panels side by side, the lab frame above the intruders'
    // frame; colour wheel and length key on the right.
    const double half_h = ctx.real("fig3.half_height");
    const double wheel_room = 44.0;
    const int np = static_cast<int>(panels.size());
    double d_to_pt = 0.0;  // panel scale, pt per d (the same in every panel)
    auto layout = [&](Canvas& c, bool draw) -> double {
      const double gap = 5.0, top = 13.0, row_gap = 14.0;
      const double avail = c.width_pt() - wheel_room;
      // The first panel carries the y labels; the others get frames of the
      // same size to its right.
      Rect first_frame;
      {
        const auto& pd = panels.front();
        Panel probe(c, c.bounds());
        probe.x_axis(-pd.lx / 2, pd.lx / 2)
            .y_axis(-half_h, half_h)
            .x_label("x/d")
            .y_label("y/d")
            .x_tick_target(3);
        probe.fit_into(Rect{3.0, top, avail, c.height_pt() - 3.0});
        // Frame width w solves x0 + np w + (np - 1) gap = avail.
        const double w = (avail - probe.frame().x0 - gap * (np - 1)) / np;
        const double h = w * (2.0 * half_h) / pd.lx;
        first_frame = Rect{probe.frame().x0, top, probe.frame().x0 + w, top + h};
        d_to_pt = w / pd.lx;
      }
      double bottom = 0.0;
      for (int row = 0; row < 2; ++row) {
        const bool relative = row == 1;
        const double y0 = first_frame.y0 + row * (first_frame.height() + row_gap);
        for (int k = 0; k < np; ++k) {
          const auto& pd = panels[std::size_t(k)];
          AxesStyle st;
          st.y_tick_labels = k == 0;
          st.x_tick_labels = relative;
          const double x0 = first_frame.x0 + k * (first_frame.width() + gap);
          Panel p(c, Rect{x0, y0, x0 + first_frame.width(), y0 + first_frame.height()});
          p.x_axis(-pd.lx / 2, pd.lx / 2).y_axis(-half_h, half_h).x_tick_target(3);
          if (relative) p.x_label("x/d");
          if (k == 0) p.y_label("y/d");
          if (draw) {
            std::vector<Segment> segs;
            for (std::size_t i = 0; i < pd.ux.size(); ++i) {
              const double ux = pd.ux[i] - (relative ? pd.U_x : 0.0);
              const double uy = pd.uy[i] - (relative ? pd.U_y : 0.0);
              if (!(std::hypot(ux, uy) > 0)) continue;
              segs.push_back({{pd.x0[i], pd.y0[i]},
                              {pd.x0[i] + magnify * ux, pd.y0[i] + magnify * uy},
                              line_w,
                              angle_color(std::atan2(uy, ux))});
            }
            p.segments(segs, Cap::round);
            std::vector<Disk> intr;
            for (std::size_t i = 0; i < pd.intruders.size(); ++i)
              intr.push_back(
                  {pd.intruders[i], pd.intruder_r[i], colors::light_gray, colors::black, 0.6});
            p.disks(intr);
            p.draw_axes(st);
            std::string tag = std::string("(") + char('a' + row * np + k) +
                              ") \\Delta = " + number_text(pd.delta) + "d";
            if (pd.stop_reason == "stuck") tag += " (stuck)";
            if (relative) tag += ", pair's frame";
            c.text({p.frame().x0, p.frame().y0 - 3.0}, tag,
                   TextStyle(6.5, HAlign::left, VAlign::bottom));
          }
          bottom = std::max(bottom, p.axes_box(st).y1);
        }
      }
      if (draw) {
        const double cx = c.width_pt() - wheel_room / 2 - 1.0;
        color_wheel(c, {cx, first_frame.y0 + 0.5 * first_frame.height()}, 12.0);
        // The length key: the 99th percentile as drawn, and the factor.
        const double ky = first_frame.y1 + 0.5 * row_gap + 0.5 * first_frame.height();
        const double len_pt = magnify * u99 * d_to_pt;
        c.line({cx - 0.5 * len_pt, ky}, {cx + 0.5 * len_pt, ky},
               Stroke(colors::black, std::max(line_w, 0.6)));
        TextStyle ks(5.5, HAlign::center, VAlign::top);
        char a[48], m[48];
        std::snprintf(a, sizeof a, "|u| = %.2g d", u99);
        std::snprintf(m, sizeof m, "drawn \\times%.3g", magnify);
        const Rect r1 = c.text({cx, ky + 3.0}, a, ks);
        const Rect r2 = c.text({cx, r1.y1 + 1.0}, m, ks);
        c.text({cx, r2.y1 + 1.0}, "over 50 t_0", ks);
      }
      return bottom;
    };
    Canvas scratch(page.width_in, 3.0, page.dpi);
    const double bottom = layout(scratch, false);
    Canvas canvas(page.width_in, (bottom + 3.0) / 72.0, page.dpi);
    layout(canvas, true);
    out.files = figure_files(canvas);
    out.extra.put_scalar("force", ctx.real("fig3.force"), "k_n d", "F_drag of the runs");
    out.extra.put_scalar("u99", u99, "d", "99th percentile of |u| over both panels");
    out.extra.put_scalar("line_width", line_w, "pt", "width of every segment");
    for (std::size_t k = 0; k < panels.size(); ++k) {
      out.extra.put_scalar("U_x/" + std::to_string(k), panels[k].U_x, "d",
                           "the intruders' displacement x over the gap, panel k");
      out.extra.put_scalar("U_y/" + std::to_string(k), panels[k].U_y, "d",
                           "the intruders' displacement y over the gap, panel k");
    }
    out.extra.put_scalar("length_magnification", magnify, "1",
                         "drawn line length over the displacement");
    out.summary = {{"force", ctx.real("fig3.force")}, {"u99", u99}, {"rows", t.rows()}};
    for (const auto& p : panels)
      out.summary["stop_reason_Delta_" + number_text(p.delta)] = p.stop_reason;
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"fig3.force", "fig3.Delta", "fig3.line_width", "fig3.half_height", "fig3.length_scale"};
  }
};

}  // namespace

const pipeline::Stage& fig3_stage() {
  static const Fig3Stage stage;
  return stage;
}

}  // namespace granudrag::figures
