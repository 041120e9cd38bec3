// Stress figures (Figs. 5-9) from small synthetic `stress` and `fit`
// artifacts: sigma* = sigma/(F_drag/(pi d)) with the stress artifact's F_drag,
// the c_0/2 convention of the Fourier lines, the order and signs of x_i, the
// fields and contour levels of the maps, the side means of sigma_yy, and
// pixels: PNG size from the dpi, byte-identical re-renders, a contour of a
// known field where it must be, filled and open markers.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>

#include "figure_test_support.h"
#include "figures/figure_stage.h"
#include "figures/figures.h"
#include "figures/stress_figures.h"
#include "model/parameters.h"

using namespace granudrag;
using namespace granudrag::figures;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kF = 0.012;        // F_drag of the synthetic stress artifact
constexpr double kUnit = kF / kPi;  // F_drag/(pi d)
constexpr double kDelta = 20.0, kD = 10.0;
constexpr int kK = 32;  // ring points

using granudrag::testing::NullProgress;

const char* kConfig = R"(
figures:
  dpi: DPI
experiments:
  stress_fields:
    target: fit
    fixed:
      drag:
        force: 0.012
      stress:
        seeds: 2
)";

io::Config config(double dpi = 300) {
  std::string text = kConfig;
  text.replace(text.find("DPI"), 3, std::to_string(int(dpi)));
  return io::parse_config(text, "test.yaml", model::paper_schema());
}

std::vector<double> grid_x() {
  std::vector<double> x;
  for (int i = 0; i < 62; ++i) x.push_back(-30.5 + i);
  return x;
}
std::vector<double> grid_y() {
  std::vector<double> y;
  for (int j = 0; j < 81; ++j) y.push_back(-40.0 + j);
  return y;
}
// A field f(x, y) (in sigma*) on the grid, in k_n.
std::vector<double> field(const std::function<double(double, double)>& f) {
  std::vector<double> v;
  for (double y : grid_y())
    for (double x : grid_x()) v.push_back(f(x, y) * kUnit);
  return v;
}
double theta(int k) {
  return -kPi + (k + 0.5) * 2.0 * kPi / kK;
}

io::ArtifactData stress_artifact() {
  io::ArtifactData d;
  d.put_scalar("F_drag", kF, "k_n d", "");
  d.put_scalar("Delta", kDelta, "d", "");
  d.put_scalar("D", kD, "d", "");
  std::vector<double> t, rr, rt, tt, err, x, y, yy;
  for (int k = 0; k < kK; ++k) {
    const double v = theta(k);
    t.push_back(v);
    rr.push_back((0.2 + 0.1 * std::cos(v)) * kUnit);
    rt.push_back(0.05 * std::sin(2 * v) * kUnit);
    tt.push_back(0.1 * kUnit);
    err.push_back(0.01 * kUnit);
    // The ring as a circle of radius 5.5 d about the upper centre, at polar
    // angle theta(k); sigma*_yy = 1 + 0.5 sin(polar angle).
    x.push_back(5.5 * std::cos(v));
    y.push_back(0.5 * kDelta + 5.5 * std::sin(v));
    yy.push_back((1.0 + 0.5 * std::sin(v)) * kUnit);
  }
  d.put("surface/theta", t, "1", "");
  d.put("surface/upper/rr", rr, "k_n", "");
  d.put("surface/upper/rt", rt, "k_n", "");
  d.put("surface/upper/tt", tt, "k_n", "");
  for (const char* c : {"rr", "rt", "tt", "yy"})
    d.put(std::string("surface/upper/") + c + "_err", err, "k_n", "");
  d.put("surface/upper/x", x, "d", "");
  d.put("surface/upper/y", y, "d", "");
  d.put("surface/upper/yy", yy, "k_n", "");
  d.put("field/x", grid_x(), "d", "");
  d.put("field/y", grid_y(), "d", "");
  d.put("field/sigma_xx", field([](double x, double) { return 0.01 * x; }), "k_n", "");
  // Symmetric part (xy + yx)/2 = 0.01 x.
  d.put("field/sigma_xy", field([](double x, double) { return 0.02 * x; }), "k_n", "");
  d.put("field/sigma_yx", field([](double, double) { return 0.0; }), "k_n", "");
  d.put("field/sigma_yy", field([](double, double y) { return 0.004 * y; }), "k_n", "");
  return d;
}

// x_i of the synthetic fit: E = -0.4, B1 = +0.35 (in F/(pi d)), the rest
// alternating in sign and falling.
double x_star(int i) {
  if (i == 1) return -0.4;
  if (i == 21) return 0.35;
  return (i % 2 ? -1.0 : 1.0) * std::pow(10.0, -1.0 - 0.2 * i);
}

io::ArtifactData fit_artifact() {
  io::ArtifactData d;
  std::vector<double> c_rr(9, 0.0), s0(9, 0.0), c_rt(9, 0.0), s_rt(9, 0.0), c_tt(9, 0.0);
  c_rr[0] = 0.4 * kUnit;  // c_0/2 = 0.2
  c_rr[1] = 0.1 * kUnit;
  s_rt[2] = 0.05 * kUnit;
  c_tt[0] = 0.2 * kUnit;
  d.put("fourier/rr_c", c_rr, "k_n", "");
  d.put("fourier/rr_s", s0, "k_n", "");
  d.put("fourier/rt_c", c_rt, "k_n", "");
  d.put("fourier/rt_s", s_rt, "k_n", "");
  d.put("fourier/tt_c", c_tt, "k_n", "");
  d.put("fourier/tt_s", s0, "k_n", "");
  std::vector<double> X, E;
  for (int i = 1; i <= 35; ++i) {
    X.push_back(x_star(i) * kUnit);
    // x7 is within 2 sigma of zero (error 0.8 |x7|): its sign is not resolved.
    E.push_back((i == 7 ? 0.8 : 0.1) * std::abs(x_star(i)) * kUnit);
  }
  d.put("X", X, "k_n d", "");
  d.put("X_err", E, "k_n d", "");
  for (const char* g : {"airy/", "two_term/"}) {
    d.put(std::string(g) + "x", grid_x(), "d", "");
    d.put(std::string(g) + "y", grid_y(), "d", "");
  }
  auto outside = [](double x, double y, double v) {
    return std::hypot(x, y - 0.5 * kDelta) < 0.5 * kD || std::hypot(x, y + 0.5 * kDelta) < 0.5 * kD
               ? std::nan("")
               : v;
  };
  d.put("airy/sigma_xx", field([&](double x, double y) { return outside(x, y, 0.003 * y); }), "k_n",
        "");
  d.put("airy/sigma_xy", field([&](double x, double y) { return outside(x, y, -0.002 * x); }),
        "k_n", "");
  d.put("airy/sigma_yy", field([&](double x, double y) { return outside(x, y, 0.001 * y); }), "k_n",
        "");
  d.put("two_term/sigma_xy", field([&](double x, double y) { return outside(x, y, 0.01 * x); }),
        "k_n", "");
  return d;
}

pipeline::StageResult run_stage(const pipeline::Stage& stage, const io::Config& cfg) {
  static std::vector<std::unique_ptr<io::ArtifactData>> keep;
  std::map<std::string, const io::ArtifactData*> inputs;
  std::vector<std::string> order;
  for (const auto& in : stage.inputs(cfg)) {
    keep.push_back(
        std::make_unique<io::ArtifactData>(in.stage == "fit" ? fit_artifact() : stress_artifact()));
    inputs[in.name] = keep.back().get();
    order.push_back(in.name);
  }
  NullProgress progress;
  pipeline::StageContext ctx(stage, cfg, inputs, progress, 1);
  ctx.set_input_names(order);
  return stage.run(ctx);
}

bool dark(const render::Image& im, int x, int y) {
  const std::uint8_t* p = im.pixel(x, y);
  return p[0] + p[1] + p[2] < 200;
}
// A dark (contour line) pixel within +-r px of `at`.
bool dark_near(const render::Image& im, render::Vec2 at, int r) {
  for (int y = int(at.y) - r; y <= int(at.y) + r; ++y)
    for (int x = int(at.x) - r; x <= int(at.x) + r; ++x)
      if (x >= 0 && y >= 0 && x < im.width && y < im.height && dark(im, x, y)) return true;
  return false;
}

}  // namespace

TEST(StressFigures, RegisteredWithTheirOwnKeysAndInputs) {
  register_figures();
  for (const char* n : {"fig5", "fig6", "fig7", "fig8", "fig9"})
    ASSERT_NE(pipeline::find_stage(n), nullptr) << n;
  auto has = [](const char* stage, const std::string& key) {
    auto k = pipeline::find_stage(stage)->keys();
    return std::find(k.begin(), k.end(), key) != k.end();
  };
  EXPECT_TRUE(has("fig7", "fig7.levels_xy"));
  EXPECT_FALSE(has("fig7", "fig8.levels"));  // editing Fig. 8's levels leaves Fig. 7 alone
  EXPECT_TRUE(has("fig8", "fig8.levels"));
  EXPECT_TRUE(has("fig9", "fig9.angle"));
  EXPECT_TRUE(has("fig5", "figures.dpi"));

  const io::Config cfg = config();
  auto in = fig7_stage().inputs(cfg);
  ASSERT_EQ(in.size(), 2u);
  EXPECT_EQ(in[0].stage, "fit");
  EXPECT_EQ(in[1].stage, "stress");
  EXPECT_EQ(in[0].name, "fit:stress_fields/drag.force=0.012,stress.seeds=2");
  EXPECT_EQ(io::canonical_text(in[1].overrides.at("drag.force")), "0.012");
  auto in9 = fig9_stage().inputs(cfg);
  ASSERT_EQ(in9.size(), 1u);
  EXPECT_EQ(in9[0].stage, "stress");
  // Without the experiment: no inputs, and run() says what is missing.
  const io::Config bare =
      io::parse_config("figures:\n  dpi: 300\n", "bare.yaml", model::paper_schema());
  EXPECT_TRUE(fig5_stage().inputs(bare).empty());
  EXPECT_THROW(run_stage(fig5_stage(), bare), std::runtime_error);
}

TEST(StressFigures, Fig5TableIsSigmaStarWithTheFourierLines) {
  pipeline::StageResult r = run_stage(fig5_stage(), config());
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), std::size_t(kK));
  EXPECT_DOUBLE_EQ(r.data.scalar("sigma_unit"), 0.012 / kPi);
  for (int k = 0; k < kK; ++k) {
    const double v = theta(k);
    EXPECT_DOUBLE_EQ(t["theta"].values[k], v);
    // sigma* = sigma / (F/(pi d)) with F = 0.012 from the stress artifact.
    const double raw = (0.2 + 0.1 * std::cos(v)) * (0.012 / kPi);
    EXPECT_NEAR(t["sigma_rr"].values[k], raw * kPi / 0.012, 1e-13);
    EXPECT_NEAR(t["sigma_rr"].values[k], 0.2 + 0.1 * std::cos(v), 1e-13);
    EXPECT_NEAR(t["sigma_rr_err"].values[k], 0.01, 1e-14);
    // The series c_0/2 + c_1 cos: equal to the samples (c_0 = 0.4 gives 0.2).
    EXPECT_NEAR(t["series_rr"].values[k], t["sigma_rr"].values[k], 1e-13);
    EXPECT_NEAR(t["series_rt"].values[k], 0.05 * std::sin(2 * v), 1e-13);
    EXPECT_NEAR(t["series_tt"].values[k], 0.1, 1e-13);
  }
  const auto& lt = r.data.f64("series/theta");
  EXPECT_DOUBLE_EQ(lt.front(), -kPi);
  EXPECT_NEAR(lt.back(), kPi, 1e-15);
  EXPECT_NEAR(r.data.f64("series/rr").front(), 0.1, 1e-13);  // 0.2 + 0.1 cos(-pi)
  const figures::Table curves = figures::Table::load(r.data, "curves");
  EXPECT_EQ(curves["theta"].values, lt);
  EXPECT_EQ(curves["series_rr"].values, r.data.f64("series/rr"));
  EXPECT_EQ(t["sigma_rr"].unit, "1");

  render::Image im = render::decode_png(r.data.bytes("png"));
  EXPECT_EQ(im.width, 1020);  // 3.4 in x 300 dpi
  EXPECT_EQ(im.height, 780);  // fig5.height 2.6 in
}

TEST(StressFigures, Fig6OrdersX1ToX35AndFlagsSigns) {
  pipeline::StageResult r = run_stage(fig6_stage(), config());
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), 35u);
  for (int i = 1; i <= 35; ++i) {
    const std::size_t k = std::size_t(i - 1);
    EXPECT_EQ(t["i"].values[k], double(i));
    EXPECT_NEAR(t["x_star"].values[k], x_star(i), 1e-12 * std::abs(x_star(i)));
    EXPECT_NEAR(t["abs_x_star"].values[k], std::abs(x_star(i)), 1e-12 * std::abs(x_star(i)));
    EXPECT_EQ(t["negative"].values[k], x_star(i) < 0 ? 1.0 : 0.0) << i;
    EXPECT_EQ(t["significant"].values[k], i == 7 ? 0.0 : 1.0) << i;
    const double bound = std::abs(x_star(i)) * (i == 7 ? 1.0 + 2 * 0.8 : 1.0);
    EXPECT_NEAR(t["drawn_at"].values[k], bound, 1e-12 * bound) << i;
  }
  EXPECT_EQ(t["group"].values[0], 0.0);
  EXPECT_EQ(t["group"].values[20], 3.0);  // x21 = B1
  EXPECT_EQ(t["n"].values[20], 1.0);
  EXPECT_EQ(t["group"].values[28], 4.0);  // x29 = B'2
  EXPECT_EQ(t["n"].values[28], 2.0);
  EXPECT_EQ(t["x"].unit, "k_n d");
  const std::string names = r.data.attribute("coefficient_names");
  EXPECT_EQ(names.substr(0, 10), "E,F,G,D_0,");

  // E (negative): a filled circle, blue at its centre; B1 (positive): open,
  // white at its centre with a blue ring.
  render::Image im = render::decode_png(r.data.bytes("png"));
  PlotFrame f = PlotFrame::load(r.data, "spectrum");
  EXPECT_TRUE(f.log_y);
  auto rgb = [&](render::Vec2 at) { return im.pixel(int(at.x), int(at.y)); };
  const std::uint8_t* e = rgb(f.pixel(1, 0.4));
  EXPECT_LT(e[0], 60);
  EXPECT_GT(e[2], 120);
  const std::uint8_t* b = rgb(f.pixel(21, 0.35));
  EXPECT_GT(b[0] + b[1] + b[2], 700);
  bool ring = false;
  const render::Vec2 c = f.pixel(21, 0.35);
  for (int dx = 3; dx <= 9; ++dx) {
    const std::uint8_t* p = im.pixel(int(c.x) + dx, int(c.y));
    ring = ring || (p[0] < 60 && p[2] > 120);
  }
  EXPECT_TRUE(ring);
}

TEST(StressFigures, Fig7TableHoldsTheFieldsAndTheLevels) {
  pipeline::StageResult r = run_stage(fig7_stage(), config());
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), 50u * 51u);  // x nodes -24.5..24.5, y nodes -25..25
  EXPECT_EQ(r.data.f64("levels/xx"), (std::vector<double>{5.0e-2, 2.0e-3}));
  EXPECT_EQ(r.data.f64("levels/xy"), (std::vector<double>{3.0e-2, 1.0e-4, -1.0e-4, -3.0e-2}));
  for (std::size_t k = 0; k < t.rows(); k += 97) {
    const double x = t["x"].values[k], y = t["y"].values[k];
    EXPECT_LE(std::abs(x), 25.0);
    EXPECT_LE(std::abs(y), 25.0);
    EXPECT_NEAR(t["sigma_xx_sim"].values[k], 0.01 * x, 1e-12);
    EXPECT_NEAR(t["sigma_xy_sim"].values[k], 0.01 * x, 1e-12);  // (xy + yx)/2
    const double a = t["sigma_xx_airy"].values[k];
    if (std::isfinite(a)) {
      EXPECT_NEAR(a, 0.003 * y, 1e-12);
    }
    const double b = t["sigma_xy_airy"].values[k];
    if (std::isfinite(b)) {
      EXPECT_NEAR(b, -0.002 * x, 1e-12);
    }
  }
  EXPECT_EQ(t["x"].values.front(), -24.5);
  EXPECT_EQ(t["y"].values.front(), -25.0);
  // Colour scale: the 99th percentile of |0.01 x| over |x| <= 24.5, 0.245,
  // rounded up to two digits.
  EXPECT_NEAR(r.data.scalar("vmax/xx"), 0.25, 1e-12);
  // Four panels, equal and square (true aspect ratio of a square window).
  PlotFrame a = PlotFrame::load(r.data, "xx_sim"), b = PlotFrame::load(r.data, "xy_airy");
  EXPECT_NEAR(a.frame_px.width(), a.frame_px.height(), 1e-9);
  EXPECT_NEAR(a.frame_px.width(), b.frame_px.width(), 1e-9);
  EXPECT_GT(b.frame_px.x0, a.frame_px.x1);
  EXPECT_GT(b.frame_px.y0, a.frame_px.y1);

  // Byte-identical on a second render; half the dpi halves the pixels.
  pipeline::StageResult again = run_stage(fig7_stage(), config());
  EXPECT_EQ(r.data.bytes("png"), again.data.bytes("png"));
  EXPECT_EQ(r.data.bytes("csv"), again.data.bytes("csv"));
  render::Image im = render::decode_png(r.data.bytes("png"));
  render::Image half = render::decode_png(run_stage(fig7_stage(), config(150)).data.bytes("png"));
  EXPECT_EQ(im.width, 1500);  // fig7.width 5 in x 300 dpi
  EXPECT_EQ(half.width, 750);
  EXPECT_NEAR(half.height, im.height / 2.0, 1.0);
}

TEST(StressFigures, Fig8ContourOfAKnownFieldLandsWhereExpected) {
  pipeline::StageResult r = run_stage(fig8_stage(), config());
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), 50u * 51u);
  EXPECT_EQ(r.data.f64("levels/xy"), (std::vector<double>{3.0e-2, 1.0e-4, -1.0e-4, -3.0e-2}));
  // Same colour scale as Fig. 7(b): the simulation's sigma*_xy = 0.01 x.
  EXPECT_NEAR(r.data.scalar("vmax/xy"), 0.25, 1e-12);
  render::Image im = render::decode_png(r.data.bytes("png"));
  PlotFrame f = PlotFrame::load(r.data, "xy_two_term");
  // sigma*_xy = 0.01 x: the solid 3e-2 contour is the line x = 3, unbroken
  // wherever the intruders (|y -+ 10| < 5) leave it free.
  int checked = 0;
  for (double y = -24.0; y <= 24.0; y += 0.5) {
    if (std::abs(std::abs(y) - 10.0) < 6.5) continue;
    EXPECT_TRUE(dark_near(im, f.pixel(3.0, y), 2)) << "y = " << y;
    ++checked;
  }
  EXPECT_GT(checked, 40);
  // Nothing dark half-way between the contours x = 0.01 (dashed) and x = 3
  // (off the line y = 0, where the cut between the intruders is labelled).
  EXPECT_FALSE(dark_near(im, f.pixel(1.5, 3.0), 4));
  EXPECT_FALSE(dark_near(im, f.pixel(1.5, 22.0), 4));
  // The -3e-2 contour (dash-dot) at x = -3: dark somewhere along it.
  int hits = 0;
  for (double y = -24.0; y <= 24.0; y += 0.25) hits += dark_near(im, f.pixel(-3.0, y), 1);
  EXPECT_GT(hits, 20);
  // The colour at x = 12 (above 0.1 of the scale) is red, at x = -12 blue.
  const render::Vec2 pr = f.pixel(12.0, 3.0), pb = f.pixel(-12.0, 3.0);
  const std::uint8_t* red = im.pixel(int(pr.x), int(pr.y));
  const std::uint8_t* blue = im.pixel(int(pb.x), int(pb.y));
  EXPECT_GT(int(red[0]) - int(red[2]), 40);
  EXPECT_GT(int(blue[2]) - int(blue[0]), 40);
}

TEST(StressFigures, Fig9SideMeansAndSize) {
  pipeline::StageResult r = run_stage(fig9_stage(), config(150));
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), std::size_t(kK));
  // Sorted by the polar angle, outside flagged where y > Delta/2.
  for (std::size_t k = 1; k < t.rows(); ++k)
    EXPECT_LT(t["theta_polar"].values[k - 1], t["theta_polar"].values[k]);
  for (std::size_t k = 0; k < t.rows(); ++k)
    EXPECT_EQ(t["outside"].values[k], t["theta_polar"].values[k] > 0 ? 1.0 : 0.0);
  EXPECT_NEAR(t["weight"].values[0], 2.0 * kPi / kK, 1e-12);
  // sigma*_yy = 1 + 0.5 sin(theta) at 16 midpoints per side: the mean of
  // sin over a side is 1 / (16 sin(pi/32)).
  const double s = 1.0 / (16.0 * std::sin(kPi / 32.0));
  EXPECT_NEAR(r.data.scalar("mean_outside"), 1.0 + 0.5 * s, 1e-12);
  EXPECT_NEAR(r.data.scalar("mean_inside"), 1.0 - 0.5 * s, 1e-12);
  EXPECT_EQ(r.data.attribute("angle"), "polar");
  render::Image im = render::decode_png(r.data.bytes("png"));
  EXPECT_EQ(im.width, 510);   // 3.4 in x 150 dpi
  EXPECT_EQ(im.height, 360);  // 2.4 in x 150 dpi
}

TEST(StressFigures, SciMarkupAndRobustVmax) {
  EXPECT_EQ(sci_markup(5.0e-2), "5\\times10^{-2}");
  EXPECT_EQ(sci_markup(-1.0e-4), "-1\\times10^{-4}");
  EXPECT_EQ(sci_markup(2.5e-3), "2.5\\times10^{-3}");
  EXPECT_EQ(sci_markup(3.0), "3");
  render::ScalarField f(5, 1, 0.0, 4.0, 0.0, 0.0);
  f.values = {0.1, -0.2, 0.3, -0.44, std::nan("")};
  EXPECT_NEAR(robust_vmax(f, 100.0, 1.0), 0.3, 1e-12);  // 99th percentile of 4 values
}

namespace granudrag::figures {
namespace {

// Contour styles: the sign by the dash, the magnitude by the weight, so the
// caption's four levels of Fig. 7(b) and 8 are four different lines.
TEST(StressFigures, ContourLevelsAreDistinguishable) {
  const std::vector<double> levels{3.0e-2, 1.0e-4, -1.0e-4, -3.0e-2};
  const render::Stroke big = level_stroke(3.0e-2, levels), small = level_stroke(1.0e-4, levels);
  const render::Stroke neg_small = level_stroke(-1.0e-4, levels),
                       neg_big = level_stroke(-3.0e-2, levels);
  EXPECT_EQ(big.dash, render::Dash::solid);
  EXPECT_EQ(small.dash, render::Dash::solid);
  EXPECT_EQ(neg_small.dash, render::Dash::dashed);
  EXPECT_EQ(neg_big.dash, render::Dash::dashed);
  EXPECT_DOUBLE_EQ(big.width, 0.9);
  EXPECT_DOUBLE_EQ(small.width, 0.45);
  EXPECT_DOUBLE_EQ(neg_big.width, big.width);  // one magnitude, one weight
  EXPECT_GT(small.color.r, big.color.r);       // the smaller level lighter
  EXPECT_EQ(big.color.r, 0.0f);
}

}  // namespace
}  // namespace granudrag::figures

namespace granudrag::figures {
namespace {

// The residual maps: simulation - Airy at every node, per component, NaN
// inside the intruders (where the Airy field is undefined).
TEST(StressFigures, ResidualIsSimulationMinusAiry) {
  pipeline::StageResult r = run_stage(figresid_stage(), config());
  Table t = Table::load(r.data);
  ASSERT_GT(t.rows(), 100u);
  int nan = 0;
  for (std::size_t i = 0; i < t.rows(); ++i)
    for (const char* c : {"xx", "xy", "yy"}) {
      const std::string k = c;
      const double sim = t["sigma_" + k + "_sim"].values[i],
                   airy = t["sigma_" + k + "_airy"].values[i];
      const double res = t["sigma_" + k + "_residual"].values[i];
      if (std::isnan(airy)) {
        EXPECT_TRUE(std::isnan(res));
        ++nan;
        continue;
      }
      EXPECT_NEAR(res, sim - airy, 1e-12 * (1 + std::abs(sim)));
    }
  EXPECT_GT(nan, 0);
  // sigma*_yy: simulation 0.004 y, Airy 0.001 y (field() gives them in units
  // of F_drag/(pi d)): the residual is 0.003 y.
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double res = t["sigma_yy_residual"].values[i];
    if (!std::isnan(res)) {
      EXPECT_NEAR(res, 0.003 * t["y"].values[i], 1e-12);
    }
  }
}

}  // namespace
}  // namespace granudrag::figures
