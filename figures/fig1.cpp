// Fig. 1: a snapshot of the set-up -- small and large disks, the wall disks
// at y = +-Ly/2, the intruders with the F_drag arrows and the spacing Delta.
//
// Input: the `equilibrate` artifact at the config (the bed at rest before
// the drag starts). True aspect ratio; x is periodic, so disks cut by the
// frame's left and right edges are drawn again on the other side.
#include <cmath>

#include "figures/figure_stage.h"
#include "figures/figures.h"

namespace granudrag::figures {

namespace {

using namespace render;

const Color kSmall = Color::hex(0xc6dbef);
const Color kLarge = Color::hex(0x6baed6);
const Color kWall = Color::hex(0x525252);
const Color kIntruder = Color::hex(0xe6550d);
const Color kEdge = Color::hex(0x2b2b2b);

class Fig1Stage final : public FigureStage {
 public:
  std::string name() const override { return "fig1"; }
  int version() const override { return 5; }
  std::string description() const override {
    return "Fig. 1: snapshot of the set-up (disks by size, walls, intruders, F_drag)";
  }
  std::vector<std::string> upstream() const override { return {"equilibrate"}; }
  std::vector<pipeline::StageInput> figure_inputs(const io::Config&) const override {
    return {{"equilibrate", "equilibrate", {}}};
  }

  struct Extent {
    double axes_right, right, bottom;  // pt
  };
  // Draws the figure on `c` with the axes inside [0, axes_right] (pt);
  // returns the edges of what it drew.
  Extent draw(Canvas& c, const io::ArtifactData& eq, double axes_right) const {
    const auto& x = eq.f64("state/x");
    const auto& y = eq.f64("state/y");
    const auto& r = eq.f64("state/radius");
    const auto& kind = eq.i64("state/kind");
    const auto& species = eq.i64("state/species");
    const double lx = eq.scalar("state/lx"), ly = eq.scalar("state/ly");

    Panel p(c, c.bounds());
    p.x_axis(-lx / 2, lx / 2).y_axis(-ly / 2 - 0.5, ly / 2 + 0.5).x_label("x/d").y_label("y/d");
    const Rect legend_room{0.0, 0.0, axes_right, c.height_pt()};
    p.fit_into(legend_room.inset(3.0)).equal_aspect(AspectFit::shrink_frame, Corner::top_left);

    std::vector<Disk> disks, intruders;
    std::vector<Vec2> intruder_centres;
    const double edge_w = 0.12;
    for (std::size_t i = 0; i < x.size(); ++i) {
      Color fill = kind[i] == 1      ? kWall
                   : kind[i] == 2    ? kIntruder
                   : species[i] == 0 ? kSmall
                                     : kLarge;
      for (double shift : {0.0, -lx, lx}) {
        const double cx = x[i] + shift;
        if (shift != 0.0 && std::abs(cx) > lx / 2 + r[i]) continue;
        Disk d{{cx, y[i]}, r[i], fill, kEdge, kind[i] == 2 ? 0.5 : edge_w};
        (kind[i] == 2 ? intruders : disks).push_back(d);
        if (kind[i] == 2 && shift == 0.0) intruder_centres.push_back({x[i], y[i]});
      }
    }
    p.disks(disks);
    p.disks(intruders);

    // F_drag arrows from the intruder centres along +x.
    ArrowStyle as;
    as.width = 1.0;
    as.head_length = 5.0;
    as.head_width = 4.0;
    as.color = colors::black;
    double top_y = -INFINITY;
    for (const auto& ic : intruder_centres) {
      p.arrow(ic, {ic.x + 11.0, ic.y}, as);
      top_y = std::max(top_y, ic.y);
    }
    TextStyle ts(8.0, HAlign::center, VAlign::bottom);
    auto label = [&](Vec2 at_data, const std::string& text, TextStyle st) {
      const Vec2 at = p.map(at_data);
      Rect box = c.text_box(at, text, st);
      c.fill_rect(box.inset(-1.0), colors::white.with_alpha(0.85f));
      c.text(at, text, st);
    };
    if (!intruder_centres.empty()) {
      const Vec2 a = intruder_centres.front();
      label({a.x + 8.0, top_y + 1.8}, "F_{drag}", ts);
    }
    // Delta: a dimension line left of the intruders.
    if (intruder_centres.size() >= 2) {
      double y_lo = INFINITY, y_hi = -INFINITY, xc = intruder_centres.front().x;
      for (const auto& ic : intruder_centres) {
        y_lo = std::min(y_lo, ic.y);
        y_hi = std::max(y_hi, ic.y);
      }
      const double xd = xc - 9.0;
      if (intruder_centres.size() == 2) {
        ArrowStyle dim = as;
        dim.width = 0.7;
        dim.head_length = 3.5;
        dim.head_width = 3.0;
        const Vec2 mid{xd, 0.5 * (y_lo + y_hi)};
        p.arrow(mid, {xd, y_hi}, dim);
        p.arrow(mid, {xd, y_lo}, dim);
        for (double yy : {y_lo, y_hi}) {
          const Vec2 a = p.map(xd - 1.5, yy), b = p.map(xc, yy);
          c.line(a, b, Stroke(colors::black, 0.4, Dash::dashed));
        }
        TextStyle tl(8.0, HAlign::right, VAlign::middle);
        label({xd - 1.2, mid.y}, "\\Delta", tl);
      }
    }
    Rect axes = p.draw_axes();

    // Legend right of the frame.
    const Font f{FontFamily::sans, false, 7.0};
    double lx0 = p.frame().x1 + 8.0, ly0 = p.frame().y0 + 6.0, right = axes.x1;
    struct Item {
      Color c;
      double r_pt;
      std::string text;
    };
    const double s = p.x_scale();
    const std::vector<Item> items = {{kSmall, 0.5 * s, "small (d)"},
                                     {kLarge, 0.7 * s, "large (1.4d)"},
                                     {kWall, 0.5 * s, "wall"},
                                     {kIntruder, 3.0, "intruder"}};
    for (const auto& it : items) {
      c.disk({lx0 + 3.0, ly0}, std::max(it.r_pt, 1.2), it.c, kEdge, 0.25);
      TextStyle tt(7.0, HAlign::left, VAlign::middle);
      tt.font = f;
      Rect b = c.text({lx0 + 9.0, ly0}, it.text, tt);
      right = std::max(right, b.x1);
      ly0 += 11.0;
    }
    // Gravity points into the page (the bed lies on the bottom plate): the
    // usual circled cross. x is periodic: a double arrow.
    TextStyle tt(7.0, HAlign::left, VAlign::middle);
    tt.font = f;
    ly0 += 4.0;
    {
      const Vec2 g{lx0 + 3.0, ly0};
      const double rg = 3.0, k = rg * 0.7071;
      c.disk(g, rg, colors::white, colors::black, 0.5);
      c.line({g.x - k, g.y - k}, {g.x + k, g.y + k}, Stroke(colors::black, 0.5));
      c.line({g.x - k, g.y + k}, {g.x + k, g.y - k}, Stroke(colors::black, 0.5));
      right = std::max(right, c.text({lx0 + 9.0, ly0}, "g, into", tt).x1);
      right = std::max(right, c.text({lx0 + 9.0, ly0 + 8.0}, "the page", tt).x1);
    }
    ly0 += 22.0;
    {
      ArrowStyle pa;
      pa.width = 0.6;
      pa.head_length = 2.5;
      pa.head_width = 2.2;
      const Vec2 m{lx0 + 3.5, ly0};
      c.arrow(m, {m.x - 4.5, m.y}, pa);
      c.arrow(m, {m.x + 4.5, m.y}, pa);
      right = std::max(right, c.text({lx0 + 11.0, ly0}, "x periodic", tt).x1);
      right = std::max(right, c.text({lx0 + 11.0, ly0 + 8.0}, "(walls: y)", tt).x1);
    }
    return {axes.x1, right, axes.y1};
  }

  FigureOutput make(const pipeline::StageContext& ctx) const override {
    const PageStyle page = page_style(ctx);
    const io::ArtifactData& eq = ctx.input("equilibrate");
    const double h = ctx.real("fig1.height");
    // Lay out once at the full width, then trim the canvas to what was drawn.
    Canvas scratch(page.width_in, h, page.dpi);
    const Extent e = draw(scratch, eq, scratch.width_pt() - 62.0);
    const double w = std::min(page.width_in, (e.right + 4.0) / 72.0);
    Canvas canvas(w, std::min(h, (e.bottom + 3.0) / 72.0), page.dpi);
    draw(canvas, eq, e.axes_right + 3.0);

    FigureOutput out;
    Table& t = out.table;
    t.add("x", "d", "particle centre x (wrapped)");
    t.add("y", "d", "particle centre y");
    t.add("radius", "d", "radius");
    t.add_coded("kind", "particle kind", {"mobile", "wall", "intruder"});
    t.add_coded("species", "particle species", {"small", "large", "intruder"});
    const auto& x = eq.f64("state/x");
    for (std::size_t i = 0; i < x.size(); ++i)
      t.row({x[i], eq.f64("state/y")[i], eq.f64("state/radius")[i], double(eq.i64("state/kind")[i]),
             double(eq.i64("state/species")[i])});
    out.files = figure_files(canvas);
    out.summary = {{"particles", x.size()}};
    return out;
  }

 protected:
  std::vector<std::string> figure_keys() const override { return {"fig1.height"}; }
};

}  // namespace

const pipeline::Stage& fig1_stage() {
  static const Fig1Stage stage;
  return stage;
}

}  // namespace granudrag::figures
