// Force chains: the contact network of the pair at rest below F_Y and of a
// moving pair, each contact a segment between the two centres (a contact
// with an intruder ends at the intruder's surface) whose width is
// proportional to its normal force f_n (paper Eq. 2, the compressive part).
//
// Inputs: one `contacts` artifact per force in figchain.forces, at the
// config's Delta and phi (the final state of that drag run: arrested, or
// moving when the run converged). Widths are linear in f_n up to
// figchain.force_scale (by default the largest f_n over the panels), drawn
// figchain.max_width wide, so the panels share one scale and a chain twice as
// wide carries twice the force. Disks are drawn faintly for context, the
// intruders outlined. x is shifted so the intruders sit at x = 0 and
// wrapped into the box; a contact across the periodic edge is drawn at both
// ends. The key gives the force of three sample widths.
//
// Why segments between centres and not a stress map: the chains are the
// load paths that hold the pair at rest (their number and reach is what
// bottom friction must balance, Sec. 3.1), which a coarse-grained field
// (Figs. 7, 8) averages away.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "figures/figure_stage.h"
#include "figures/figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

const Color kDisk = Color::hex(0xe3e3e3);
const Color kChain = Color::hex(0x1a1a1a);
const Color kIntruderChain = Color::hex(0xd55e00);

class FigChainStage final : public FigureStage {
 public:
  std::string name() const override { return "figchain"; }
  int version() const override { return 2; }
  std::string description() const override {
    return "force chains: the contact network of the stuck and of a moving pair, width by f_n";
  }
  std::vector<std::string> upstream() const override { return {"contacts"}; }

  static std::map<std::string, io::Value> overrides(double force) {
    return {{"drag.force", force}};
  }

  std::vector<pipeline::StageInput> figure_inputs(const io::Config& config) const override {
    std::vector<pipeline::StageInput> out;
    for (double f : config.real_list("figchain.forces")) {
      auto o = overrides(f);
      out.push_back({point_name("figchain", o), "contacts", o});
    }
    return out;
  }

  struct Chain {
    Vec2 a, b;  // centre of i, then the far end (the centre of j, or the intruder's surface)
    double fn, ft;
    bool sliding, intruder;
    std::int64_t i, j;
  };
  struct PanelData {
    double force, lx, ly, delta = 0.0;
    std::string stop_reason;
    std::vector<Disk> disks, intruders;
    std::vector<Chain> chains;
    std::size_t tensile = 0;
  };

  static PanelData panel_data(const io::ArtifactData& d, double force) {
    PanelData p;
    p.force = force;
    p.lx = d.scalar("lx");
    p.ly = d.scalar("ly");
    p.stop_reason = d.attribute("stop_reason");
    const auto& x = d.f64("particles/x");
    const auto& y = d.f64("particles/y");
    const auto& r = d.f64("particles/radius");
    const auto& kind = d.i64("particles/kind");
    // Centre on the intruders (circular mean of x).
    double y_lo = INFINITY, y_hi = -INFINITY;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (kind[i] == 2) {
        y_lo = std::min(y_lo, y[i]);
        y_hi = std::max(y_hi, y[i]);
      }
    const double shift = intruder_mean_x(x, kind, p.lx);
    if (y_hi > y_lo) p.delta = y_hi - y_lo;
    std::vector<double> px(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) px[i] = wrap_periodic(x[i] - shift, p.lx);
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (kind[i] == 2) {
        p.intruders.push_back(
            {{px[i], y[i]}, r[i], colors::white.with_alpha(0.0f), colors::black, 0.6});
        continue;
      }
      for (double s : {0.0, -p.lx, p.lx}) {
        const double cx = px[i] + s;
        if (s != 0.0 && std::abs(cx) > p.lx / 2 + r[i]) continue;
        p.disks.push_back({{cx, y[i]}, r[i], kDisk, colors::transparent, 0.0});
      }
    }
    const auto& ci = d.i64("contacts/i");
    const auto& cj = d.i64("contacts/j");
    const auto& fn = d.f64("contacts/fn");
    const auto& ft = d.f64("contacts/ft");
    const auto& bx = d.f64("contacts/branch_x");
    const auto& by = d.f64("contacts/branch_y");
    const auto& ov = d.f64("contacts/overlap");
    const auto& sl = d.i64("contacts/sliding");
    for (std::size_t q = 0; q < fn.size(); ++q) {
      if (!(fn[q] > 0.0)) {
        ++p.tensile;
        continue;
      }
      const auto i = static_cast<std::size_t>(ci[q]), j = static_cast<std::size_t>(cj[q]);
      const bool with_intruder = kind[i] == 2;
      const Vec2 a{px[i], y[i]};
      Vec2 b{px[i] - bx[q], y[i] - by[q]};
      if (with_intruder) {
        // From the intruder's surface to the disk's centre: the part of the
        // branch inside the disk, where the load enters the bed.
        const double len = std::hypot(bx[q], by[q]);
        const double reach = r[i] - 0.5 * ov[q];
        const Vec2 surface{a.x - bx[q] / len * reach, a.y - by[q] / len * reach};
        p.chains.push_back({surface, b, fn[q], ft[q], sl[q] != 0, true, ci[q], cj[q]});
      } else {
        p.chains.push_back({a, b, fn[q], ft[q], sl[q] != 0, false, ci[q], cj[q]});
      }
      (void)j;
    }
    return p;
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    std::vector<PanelData> panels;
    for (double f : ctx.real_list("figchain.forces"))
      panels.push_back(panel_data(ctx.input(point_name("figchain", overrides(f))), f));
    // Only what the panels show: contacts with an end within the window.
    const double half_h = ctx.real("figchain.half_height");
    for (auto& p : panels)
      std::erase_if(p.chains, [&](const Chain& ch) {
        return std::min(std::abs(ch.a.y), std::abs(ch.b.y)) > half_h + 1.0;
      });

    double fn_max = 0.0;
    for (const auto& p : panels)
      for (const auto& ch : p.chains) fn_max = std::max(fn_max, ch.fn);
    const double f_ref = ctx.real("figchain.force_scale") > 0 ? ctx.real("figchain.force_scale")
                         : fn_max > 0                         ? fn_max
                                                              : 1.0;
    const double max_w = ctx.real("figchain.max_width");
    auto width_of = [&](double fn) { return max_w * std::min(1.0, fn / f_ref); };

    FigureOutput out;
    Table& t = out.table;
    t.add("panel", "1", "panel index (figchain.forces order); contacts within the window");
    t.add("F_drag", "k_n d", "drag force of the panel's run");
    t.add("i", "1", "particle id of the first body (an intruder is always i)");
    t.add("j", "1", "particle id of the second body");
    t.add("x_a", "d", "drawn start x (centre of i, or the intruder's surface), intruders at x = 0");
    t.add("y_a", "d", "drawn start y");
    t.add("x_b", "d", "drawn end x (centre of j, unwrapped across the periodic edge)");
    t.add("y_b", "d", "drawn end y");
    t.add("fn", "k_n d", "normal force (compressive > 0)");
    t.add("ft", "k_n d", "tangential force");
    t.add("sliding", "1", "1 at the Coulomb cap");
    t.add("width", "pt", "line width drawn");
    for (std::size_t k = 0; k < panels.size(); ++k)
      for (const auto& ch : panels[k].chains)
        t.row({double(k), panels[k].force, double(ch.i), double(ch.j), ch.a.x, ch.a.y, ch.b.x,
               ch.b.y, ch.fn, ch.ft, ch.sliding ? 1.0 : 0.0, width_of(ch.fn)});

    const double key_room = 66.0;
    const int np = static_cast<int>(panels.size());
    auto layout = [&](Canvas& c, bool draw) -> double {
      const double gap = 6.0, top = 13.0;
      const double avail = c.width_pt() - key_room;
      const auto& p0 = panels.front();
      Panel probe(c, c.bounds());
      probe.x_axis(-p0.lx / 2, p0.lx / 2).y_axis(-half_h, half_h).x_label("x/d").y_label("y/d");
      probe.fit_into(Rect{3.0, top, avail, c.height_pt() - 3.0});
      const double w = (avail - probe.frame().x0 - gap * (np - 1)) / np;
      const double h = w * (2.0 * half_h) / p0.lx;
      double bottom = 0.0;
      for (int k = 0; k < np; ++k) {
        const auto& pd = panels[std::size_t(k)];
        AxesStyle st;
        st.y_tick_labels = k == 0;
        const double x0 = probe.frame().x0 + k * (w + gap);
        Panel p(c, Rect{x0, top, x0 + w, top + h});
        p.x_axis(-pd.lx / 2, pd.lx / 2).y_axis(-half_h, half_h).x_label("x/d");
        if (k == 0) p.y_label("y/d");
        if (draw) {
          p.disks(pd.disks);
          std::vector<Segment> segs, intr_segs;
          for (const auto& ch : pd.chains) {
            const double wd = width_of(ch.fn);
            for (double s : {0.0, -pd.lx, pd.lx}) {
              const Vec2 a{ch.a.x + s, ch.a.y}, b{ch.b.x + s, ch.b.y};
              if (std::max(a.x, b.x) < -pd.lx / 2 - 1.0 || std::min(a.x, b.x) > pd.lx / 2 + 1.0)
                continue;
              (ch.intruder ? intr_segs : segs)
                  .push_back({a, b, wd, ch.intruder ? kIntruderChain : kChain});
            }
          }
          p.segments(segs, Cap::round);
          p.disks(pd.intruders);
          p.segments(intr_segs, Cap::round);
          p.draw_axes(st);
          char tag[96];
          const bool stuck = pd.stop_reason == "stuck";
          std::snprintf(tag, sizeof tag, "(%c) F*_{drag} = %s, %s", char('a' + k),
                        number_text(pd.force).c_str(), stuck ? "at rest" : "moving");
          c.text({p.frame().x0, p.frame().y0 - 3.0}, tag,
                 TextStyle(6.5, HAlign::left, VAlign::bottom));
        }
        bottom = std::max(bottom, p.axes_box(st).y1);
      }
      if (draw) {
        // Key: three sample widths with their forces.
        const double kx = c.width_pt() - key_room + 6.0;
        double ky = top + 8.0;
        TextStyle hs(6.0, HAlign::left, VAlign::middle);
        c.text({kx, ky}, "normal force f_n", hs);
        ky += 10.0;
        for (double frac : {1.0, 0.5, 0.25}) {
          c.line({kx, ky}, {kx + 14.0, ky}, Stroke(kChain, max_w * frac));
          char lbl[48];
          std::snprintf(lbl, sizeof lbl, "%.2g k_n d", f_ref * frac);
          c.text({kx + 18.0, ky}, lbl, hs);
          ky += 9.0;
        }
        ky += 4.0;
        c.line({kx, ky}, {kx + 14.0, ky}, Stroke(kIntruderChain, max_w * 0.5));
        c.text({kx + 18.0, ky}, "on an", hs);
        c.text({kx + 18.0, ky + 7.0}, "intruder", hs);
        ky += 18.0;
        TextStyle ns(5.5, HAlign::left, VAlign::top);
        Rect r = c.text({kx, ky}, "width \\propto f_n", ns);
        if (ctx.real("figchain.force_scale") == 0.0)
          r = c.text({kx, r.y1 + 1.0}, "(largest f_n)", ns);
        r = c.text({kx, r.y1 + 3.0}, "lines join centres", ns);
        c.text({kx, r.y1 + 1.0}, "\\Delta = " + number_text(panels.front().delta) + "d", ns);
      }
      return bottom;
    };
    Canvas scratch(ctx.real("figchain.width"), 4.0, page.dpi);
    const double bottom = layout(scratch, false);
    Canvas canvas(ctx.real("figchain.width"), (bottom + 3.0) / 72.0, page.dpi);
    layout(canvas, true);
    out.files = figure_files(canvas);
    out.extra.put_scalar("force_scale", f_ref, "k_n d",
                         "normal force drawn figchain.max_width wide");
    out.summary = {{"force_scale", f_ref}, {"rows", t.rows()}};
    for (const auto& p : panels) {
      const std::string f = number_text(p.force);
      out.summary["contacts_" + f] = p.chains.size();
      out.summary["tensile_" + f] = p.tensile;
      out.summary["stop_reason_" + f] = p.stop_reason;
    }
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override {
    return {"figchain.forces", "figchain.width", "figchain.half_height", "figchain.max_width",
            "figchain.force_scale"};
  }
};

}  // namespace

const pipeline::Stage& figchain_stage() {
  static const FigChainStage stage;
  return stage;
}

}  // namespace granudrag::figures
