// Lift and speed against the gap Delta - D between the intruders, for the
// rigid pair and for two intruders each dragged on its own
// (configs/extensions.yaml, part 2; docs/extensions.md).
//
// Inputs: every `steady` point of gap_rigid and gap_independent with the
// `contacts` network of its drag run's final state. Per run: the lift of
// each intruder (the steady stage's `lift`, positive = attraction, its
// production-window mean) and their mean L, V, and from the final network
// the gap's structure (analysis/bed_structure.h): its packing fraction and
// the contact forces on each intruder's inner face (toward the partner) and
// outer face. Invariant, checked before drawing: on each intruder the two
// faces add up to the engine's contact force on it in that state. Per (motion, gap, F): the mean
// over packings +- its standard error (one packing: the run's own error, (e_upper + e_lower)/2).
//
// Panels (two rows of three):
//  (a), (b) the sign of L in the (Delta - D, F) plane, rigid and
//      independent: up triangle attraction, down triangle repulsion (the
//      mean more than two standard errors from zero), open circle
//      unresolved; grey when a run of the point was stuck;
//  (c) L / F against the gap, by force (rigid solid, independent dashed);
//  (d) V against the gap;
//  (e) the packing fraction of the gap region;
//  (f) the inner and outer pushes over F of the rigid pair in the final
//      state and their difference (the lift of that state), beside the
//      production-window mean L/F of the same runs.
// Gap on a log axis.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "analysis/bed_structure.h"
#include "figures/figures.h"
#include "figures/fv.h"

namespace granudrag::figures {

namespace {

using namespace render;

const std::vector<std::string> kExperiments = {"gap_rigid", "gap_independent"};

// -1 repulsive, +1 attractive, 0 unresolved (|mean| <= 2 errors).
int sign_of(const PackingMean& s) {
  if (!std::isfinite(s.mean) || !std::isfinite(s.error)) return 0;
  if (s.mean - 2.0 * s.error > 0.0) return 1;
  if (s.mean + 2.0 * s.error < 0.0) return -1;
  return 0;
}

class FigGapStage final : public FigureStage {
 public:
  std::string name() const override { return "figgap"; }
  int version() const override { return 3; }
  std::string description() const override {
    return "lift sign, L/F, V and the gap's packing and contact pushes against Delta - D";
  }
  std::vector<std::string> upstream() const override { return {"steady", "contacts"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (const auto& p : experiment_points(config, kExperiments, "steady")) {
      out.push_back({"steady:" + p.name, "steady", p.overrides});
      out.push_back({"contacts:" + p.name, "contacts", p.overrides});
    }
    return out;
  }

  // Drawn only for a config that has the study's experiments.
  bool in_default_run(const io::Config& config) const override {
    return !figure_inputs(config).empty();
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const double D = ctx.real("scene.D");
    struct Run {
      int motion = 0;  // 0 rigid, 1 independent
      double gap = 0, F = 0, seed = 0;
      double lift = NAN, lift_error = NAN, V = NAN, V_error = NAN;
      int state = 2;
      analysis::GapStructure structure;
      double lift_final = NAN;  // lift of the final state, from its faces
    };
    std::vector<Run> runs;
    for (const auto& name : input_names(ctx)) {
      if (name.rfind("steady:", 0) != 0) continue;
      const std::string point = name.substr(7);
      const ParsedPoint pp = point_of(ctx, name);
      const io::ArtifactData& st = ctx.input(name);
      const io::ArtifactData& net = ctx.input("contacts:" + point);
      Run r;
      r.motion = pp.experiment == "gap_independent" ? 1 : 0;
      r.gap = pp.get("scene.Delta", ctx.real("scene.Delta")) - pp.get("scene.D", D);
      r.F = st.scalar("F_drag");
      r.seed = pp.get("pack.seed", double(ctx.integer("pack.seed")));
      r.state = state_code(st);
      const PairLift pl = pair_lift(st);
      r.lift = pl.lift;
      r.lift_error = pl.error;
      r.V = r.state == 0 ? 0.0 : st.scalar("V");
      r.V_error = r.state == 0 ? 0.0 : st.scalar("V_error");
      const analysis::BedSnapshot bed{net.f64("particles/x"),
                                      net.f64("particles/y"),
                                      net.f64("particles/vx"),
                                      net.f64("particles/radius"),
                                      {},
                                      net.i64("particles/kind"),
                                      net.scalar("lx"),
                                      net.scalar("ly")};
      r.structure = analysis::gap_structure(bed, {net.i64("contacts/i"), net.i64("contacts/j"),
                                                  net.f64("contacts/fx"), net.f64("contacts/fy")});
      r.lift_final = 0.5 * (r.structure.lift(0) + r.structure.lift(1));
      // The faces add up to the engine's contact force (intruders in id
      // order; as a lift: lower +F_y, upper -F_y).
      const auto& engine = net.f64("intruder_fy");
      std::vector<double> iy;
      for (std::size_t j = 0; j < bed.kind.size(); ++j)
        if (bed.kind[j] == 2) iy.push_back(bed.y[j]);
      if (iy.size() != 2 || engine.size() != 2)
        throw std::runtime_error("figgap: " + point + ": the network has not two intruders");
      const bool first_lower = iy[0] < iy[1];
      const double engine_lift[2] = {first_lower ? engine[0] : engine[1],
                                     -(first_lower ? engine[1] : engine[0])};
      for (int k = 0; k < 2; ++k)
        if (std::abs(r.structure.lift(k) - engine_lift[k]) >
            1e-9 * (std::abs(engine_lift[k]) + r.F))
          throw std::runtime_error(
              "figgap: " + point + ": the faces of intruder " + std::to_string(k) + " add up to " +
              number_text(r.structure.lift(k)) + ", the engine's contact force to " +
              number_text(engine_lift[k]));
      runs.push_back(r);
    }
    std::stable_sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
      return std::tie(a.motion, a.F, a.gap, a.seed) < std::tie(b.motion, b.F, b.gap, b.seed);
    });

    FigureOutput out;
    Table& t = out.table;
    t.add_coded("motion", "intruder.motion", {"rigid", "independent"});
    t.add("gap", "d", "Delta - D at the start");
    t.add("F_drag", "k_n d", "drag force on each intruder");
    t.add("pack_seed", "1", "packing");
    t.add_coded("state", "steady state of the run", {"stuck", "creeping", "moving"});
    t.add("V", "d/sqrt(m/k_n)", "steady speed (0 stuck)");
    t.add("V_error", "d/sqrt(m/k_n)", "standard error of V");
    t.add("lift", "k_n d", "mean lift of the two intruders (> 0 attractive), production window");
    t.add("lift_error", "k_n d", "(e_upper + e_lower) / 2");
    t.add("gap_final", "d", "gap in the final state");
    t.add("gap_packing_fraction", "1", "disk area fraction of the gap region, final state");
    t.add("gap_disks", "1", "disk centres inside the gap region, final state");
    t.add("inner_push", "k_n d", "contact push apart on the inner faces, mean of the two");
    t.add("outer_push", "k_n d", "contact push together on the outer faces, mean of the two");
    t.add("lift_final", "k_n d", "outer_push - inner_push: the lift of the final state");
    t.add("bridged", "1", "1 if a contact path through the gap joins the intruders, final state");
    for (const Run& r : runs) {
      const auto& s = r.structure;
      t.row({double(r.motion), r.gap, r.F, r.seed, double(r.state), r.V, r.V_error, r.lift,
             r.lift_error, s.gap, s.packing_fraction, double(s.disks),
             0.5 * (s.inner_push[0] + s.inner_push[1]), 0.5 * (s.outer_push[0] + s.outer_push[1]),
             r.lift_final, s.bridged ? 1.0 : 0.0});
    }

    // Per (motion, F, gap) over packings.
    struct Point {
      int motion;
      double F, gap;
      PackingMean lift_over_F, V, phi_gap, inner, outer, final_lift, bridged;
      bool any_stuck = false;
      int sign = 0;
    };
    std::map<std::tuple<int, double, double>, std::vector<const Run*>> groups;
    for (const Run& r : runs) groups[{r.motion, r.F, r.gap}].push_back(&r);
    std::vector<Point> points;
    for (const auto& [k, rs] : groups) {
      Point p{std::get<0>(k), std::get<1>(k), std::get<2>(k), {}, {}, {}, {}, {}, {}, {}};
      std::vector<double> l, v, phi, in, outp, fl, br;
      for (const Run* r : rs) {
        l.push_back(r->lift / r->F);
        v.push_back(r->V);
        phi.push_back(r->structure.packing_fraction);
        in.push_back(0.5 * (r->structure.inner_push[0] + r->structure.inner_push[1]) / r->F);
        outp.push_back(0.5 * (r->structure.outer_push[0] + r->structure.outer_push[1]) / r->F);
        fl.push_back(r->lift_final / r->F);
        br.push_back(r->structure.bridged ? 1.0 : 0.0);
        p.any_stuck = p.any_stuck || r->state == 0;
      }
      const Run& r0 = *rs.front();
      p.lift_over_F = packing_mean(l, r0.lift_error / r0.F);
      p.V = packing_mean(v, r0.V_error);
      p.phi_gap = packing_mean(phi);
      p.inner = packing_mean(in);
      p.outer = packing_mean(outp);
      p.final_lift = packing_mean(fl);
      p.bridged = packing_mean(br);
      p.sign = sign_of(p.lift_over_F);
      points.push_back(p);
    }
    Table& agg = out.curves;
    agg.add_coded("motion", "intruder.motion", {"rigid", "independent"});
    agg.add("F_drag", "k_n d", "drag force on each intruder");
    agg.add("gap", "d", "Delta - D");
    agg.add("packings", "1", "runs averaged");
    agg.add("lift_over_F", "1", "mean L/F over packings");
    agg.add("lift_over_F_error", "1", "its standard error (one packing: the run's error)");
    agg.add_coded("lift_sign", "sign of L beyond two standard errors",
                  {"repulsive", "unresolved", "attractive"});
    agg.add("V", "d/sqrt(m/k_n)", "mean V over packings");
    agg.add("V_error", "d/sqrt(m/k_n)", "its standard error");
    agg.add("gap_packing_fraction", "1", "mean over packings");
    agg.add("gap_packing_fraction_error", "1", "its standard error");
    agg.add("inner_push_over_F", "1", "mean inner push / F");
    agg.add("outer_push_over_F", "1", "mean outer push / F");
    agg.add("lift_final_over_F", "1", "mean (outer - inner) / F, final state");
    agg.add("bridged_fraction", "1",
            "fraction of the final states with a contact path across the gap");
    agg.add("any_stuck", "1", "1 if a run of the point ended stuck");
    for (const Point& p : points)
      agg.row({double(p.motion), p.F, p.gap, double(p.lift_over_F.n), p.lift_over_F.mean,
               p.lift_over_F.error, double(p.sign + 1), p.V.mean, p.V.error, p.phi_gap.mean,
               p.phi_gap.error, p.inner.mean, p.outer.mean, p.final_lift.mean, p.bridged.mean,
               p.any_stuck ? 1.0 : 0.0});

    // ---- drawing
    std::set<double> gaps, forces;
    for (const Point& p : points) {
      gaps.insert(p.gap);
      forces.insert(p.F);
    }
    const double g_lo = gaps.empty() ? 0.3 : *gaps.begin() / 1.5;
    const double g_hi = gaps.empty() ? 30.0 : *gaps.rbegin() * 1.5;
    std::vector<Tick> gap_ticks;
    for (double g : gaps) gap_ticks.push_back({g, number_text(g), true});
    const Color force_color[4] = {colors::blue, colors::red, colors::green, colors::purple};
    auto color_of = [&](double f) {
      int i = 0;
      for (double x : forces) {
        if (x == f) return force_color[i % 4];
        ++i;
      }
      return colors::black;
    };

    const double width = ctx.real("figgap.width"), height = ctx.real("figgap.height");
    Canvas canvas(width, height, page_style(ctx).dpi);
    const Rect all = canvas.bounds().inset(3.0);
    const std::vector<Rect> cells = grid_frames(all, 2, 3, 8.0, 8.0);
    const char* tags[6] = {"(a) rigid", "(b) independent", "(c)", "(d)", "(e)", "(f) rigid"};
    auto inner_area = [&](int k) {
      canvas.text({cells[k].x0, cells[k].y0}, tags[k], TextStyle(8.0, HAlign::left, VAlign::top));
      return Rect{cells[k].x0, cells[k].y0 + 10.0, cells[k].x1, cells[k].y1};
    };

    // (a), (b): sign maps.
    double f_lo = forces.empty() ? 0.02 : *forces.begin(),
           f_hi = forces.empty() ? 0.05 : *forces.rbegin();
    const double f_pad = std::max(0.15 * (f_hi - f_lo), 0.003);
    for (int motion = 0; motion < 2; ++motion) {
      const Rect a = inner_area(motion);
      Panel p(canvas, a);
      p.x_axis(g_lo, g_hi, Scale::log).y_axis(f_lo - f_pad, f_hi + 4.2 * f_pad);
      p.x_ticks(gap_ticks).x_label("(\\Delta - D) / d").y_label("F^*_{drag}");
      p.fit_into(a);
      Marker attract{MarkerShape::triangle_up, 5.0, colors::blue, true};
      Marker repel{MarkerShape::triangle_down, 5.0, colors::red, true};
      Marker unresolved{MarkerShape::circle, 4.0, colors::black, false};
      for (const Point& q : points) {
        if (q.motion != motion) continue;
        Marker m = q.sign > 0 ? attract : q.sign < 0 ? repel : unresolved;
        if (q.any_stuck) m.color = colors::gray;
        const double x[1] = {q.gap}, y[1] = {q.F};
        p.markers(x, y, m);
      }
      p.draw_axes();
      if (motion == 0)
        p.legend({{"attraction (L > 2\\sigma)", attract, std::nullopt},
                  {"repulsion (L < -2\\sigma)", repel, std::nullopt},
                  {"|L| < 2\\sigma; grey: a run stuck", unresolved, std::nullopt},
                  {"L > 0: attraction", std::nullopt, std::nullopt}},
                 Corner::top_left);
      PlotFrame::of(p, canvas, true, false)
          .store(out.extra, motion == 0 ? "sign_rigid" : "sign_independent");
    }

    // A gap-axis panel of one PackingMean per point, by force and motion.
    using Value = PackingMean (*)(const Point&);
    auto series_panel = [&](int k, const std::string& y_label, Value value, bool zero_line,
                            const std::string& store_as, bool legend, bool motion_legend) {
      const Rect a = inner_area(k);
      double lo = INFINITY, hi = -INFINITY;
      for (const Point& q : points) {
        const PackingMean s = value(q);
        if (!std::isfinite(s.mean)) continue;
        const double e = std::isfinite(s.error) ? s.error : 0.0;
        lo = std::min(lo, s.mean - e);
        hi = std::max(hi, s.mean + e);
      }
      if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
      if (zero_line) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
      const double span = std::max(hi - lo, 1e-6);
      Panel p(canvas, a);
      p.x_axis(g_lo, g_hi, Scale::log).y_axis(lo - 0.08 * span, hi + (legend ? 0.45 : 0.1) * span);
      p.x_ticks(gap_ticks).x_label("(\\Delta - D) / d").y_label(y_label);
      p.fit_into(a);
      if (zero_line) {
        const double zx[2] = {g_lo, g_hi}, zy[2] = {0.0, 0.0};
        p.line(zx, zy, Stroke(colors::gray, 0.5, Dash::dotted));
      }
      std::vector<LegendEntry> entries;
      for (int motion = 0; motion < 2; ++motion)
        for (double f : forces) {
          std::vector<double> x, y, l, u;
          for (const Point& q : points) {
            if (q.motion != motion || q.F != f) continue;
            const PackingMean s = value(q);
            if (!std::isfinite(s.mean)) continue;
            const double e = std::isfinite(s.error) ? s.error : 0.0;
            x.push_back(q.gap * (motion == 0 ? 0.97 : 1.03));
            y.push_back(s.mean);
            l.push_back(s.mean - e);
            u.push_back(s.mean + e);
          }
          const Color c = color_of(f);
          Marker m{motion == 0 ? MarkerShape::circle : MarkerShape::square, 3.5, c, motion == 0};
          ErrorBarStyle eb;
          eb.color = c;
          eb.cap = 0.0;
          p.error_bars(x, l, u, eb);
          p.line(x, y, Stroke(c, 0.5, motion == 0 ? Dash::solid : Dash::dashed));
          p.markers(x, y, m);
          if (motion == 0 && legend && !x.empty())
            entries.push_back({"F^*_{drag} = " + number_text(f), m, std::nullopt});
        }
      p.draw_axes();
      if (legend) p.legend(entries, Corner::top_right);
      if (motion_legend)
        p.legend({{"rigid", Marker{MarkerShape::circle, 3.5, colors::black, true},
                   Stroke(colors::black, 0.5)},
                  {"independent", Marker{MarkerShape::square, 3.5, colors::black, false},
                   Stroke(colors::black, 0.5, Dash::dashed)}},
                 Corner::bottom_right);
      PlotFrame::of(p, canvas, true, false).store(out.extra, store_as);
    };
    series_panel(
        2, "L / F_{drag}", [](const Point& q) { return q.lift_over_F; }, true, "lift", false,
        false);
    series_panel(
        3, "V^*", [](const Point& q) { return q.V; }, false, "speed", true, false);
    series_panel(
        4, "\\varphi in the gap", [](const Point& q) { return q.phi_gap; }, false, "gap_phi", false,
        true);

    // (f) the faces of the rigid pair.
    {
      const Rect a = inner_area(5);
      double lo = 0.0, hi = 0.0;
      for (const Point& q : points)
        if (q.motion == 0)
          for (const PackingMean* s : {&q.inner, &q.outer, &q.final_lift, &q.lift_over_F})
            if (std::isfinite(s->mean)) {
              lo = std::min(lo, s->mean);
              hi = std::max(hi, s->mean);
            }
      const double span = std::max(hi - lo, 1e-6);
      Panel p(canvas, a);
      p.x_axis(g_lo, g_hi, Scale::log).y_axis(lo - 0.08 * span, hi + 0.5 * span);
      p.x_ticks(gap_ticks).x_label("(\\Delta - D) / d").y_label("push / F_{drag}");
      p.fit_into(a);
      const double zx[2] = {g_lo, g_hi}, zy[2] = {0.0, 0.0};
      p.line(zx, zy, Stroke(colors::gray, 0.5, Dash::dotted));
      for (double f : forces) {
        std::vector<double> x, in, outp, fl, mean;
        for (const Point& q : points)
          if (q.motion == 0 && q.F == f) {
            x.push_back(q.gap);
            in.push_back(q.inner.mean);
            outp.push_back(q.outer.mean);
            fl.push_back(q.final_lift.mean);
            mean.push_back(q.lift_over_F.mean);
          }
        const Color c = color_of(f);
        p.line(x, in, Stroke(c, 0.5));
        p.markers(x, in, Marker{MarkerShape::triangle_down, 3.5, c, true});
        p.line(x, outp, Stroke(c, 0.5, Dash::dashed));
        p.markers(x, outp, Marker{MarkerShape::triangle_up, 3.5, c, false});
        p.line(x, fl, Stroke(c, 0.5, Dash::dotted));
        p.markers(x, mean, Marker{MarkerShape::diamond, 3.0, c, false});
      }
      p.draw_axes();
      p.legend({{"inner face (pushes apart)",
                 Marker{MarkerShape::triangle_down, 3.5, colors::black, true},
                 Stroke(colors::black, 0.5)},
                {"outer face (pushes together)",
                 Marker{MarkerShape::triangle_up, 3.5, colors::black, false},
                 Stroke(colors::black, 0.5, Dash::dashed)},
                {"outer - inner: L, final state", std::nullopt,
                 Stroke(colors::black, 0.5, Dash::dotted)},
                {"L, production mean", Marker{MarkerShape::diamond, 3.0, colors::black, false},
                 std::nullopt}},
               Corner::top_right);
      PlotFrame::of(p, canvas, true, false).store(out.extra, "faces");
    }

    out.files = figure_files(canvas);
    int attractive = 0, repulsive = 0;
    for (const Point& p : points) {
      attractive += p.sign > 0;
      repulsive += p.sign < 0;
    }
    out.summary = {{"runs", runs.size()},
                   {"points", points.size()},
                   {"attractive", attractive},
                   {"repulsive", repulsive}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figgap.width", "figgap.height", "scene.D", "scene.Delta", "pack.seed"};
  }
};

}  // namespace

const pipeline::Stage& figgap_stage() {
  static const FigGapStage stage;
  return stage;
}

}  // namespace granudrag::figures
