// Figure stages from small synthetic artifacts: the data table first (values,
// units, order, stuck flags, the Eq. (4) and Fig. 4 fits), then properties
// of the PNG (pixel size from the dpi, byte-identical on a second render,
// marker colours where the markers must be).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "figure_test_support.h"
#include "figures/figure_stage.h"
#include "figures/figures.h"
#include "model/parameters.h"

using namespace granudrag;
using namespace granudrag::figures;

namespace {

using granudrag::testing::color_distance;
using granudrag::testing::coord;
using granudrag::testing::nearest_color;
using granudrag::testing::NullProgress;
using granudrag::testing::run_stage;

const char* kConfig = R"(
figures:
  dpi: DPI
experiments:
  fig2_delta:
    target: steady
    grid:
      scene.Delta: [20.0, 15.0]
      drag.force: [0.04, 0.02]
  fig2_single:
    target: steady
    fixed:
      scene:
        N_intruder: 1
    grid:
      drag.force: SINGLE
  fig4_yield:
    target: yield
    fixed:
      scene:
        Delta: 15.0
    grid:
      bottom.mu_b: [0.2, 0.1]
)";

// single: the single intruder's forces (stuck at 0.02, moving at 0.04).
io::Config config(double dpi = 300, const std::string& single = "[0.04, 0.02]") {
  std::string text = kConfig;
  text.replace(text.find("DPI"), 3, std::to_string(int(dpi)));
  text.replace(text.find("SINGLE"), 6, single);
  return io::parse_config(text, "test.yaml", model::paper_schema());
}

io::ArtifactData steady(double F, double V, double err, const std::string& state) {
  io::ArtifactData d;
  d.put_scalar("F_drag", F, "k_n d", "");
  d.put_scalar("V", V, "d/sqrt(m/k_n)", "");
  d.put_scalar("V_error", err, "d/sqrt(m/k_n)", "");
  d.set_attribute("state", state);
  // As the steady stage flags them: moving runs here converged, stuck ones
  // ended on the stuck rule, creeping ones on max_time.
  d.set_attribute("quality", state == "moving"  ? "steady"
                             : state == "stuck" ? "stuck"
                                                : "max_time");
  d.set_attribute("stop_reason", state == "moving"  ? "converged"
                                 : state == "stuck" ? "stuck"
                                                    : "max_time");
  return d;
}

io::ArtifactData yield(double lo, double hi) {
  io::ArtifactData d;
  d.put_scalar("F_lo", lo, "k_n d", "");
  d.put_scalar("F_hi", hi, "k_n d", "");
  d.put_scalar("F_Y", 0.5 * (lo + hi), "k_n d", "");
  d.put("probe_force", {lo, hi, lo}, "k_n d", "");
  d.set_attribute("status", "done");
  return d;
}

io::ArtifactData fig2_input(const pipeline::StageInput& in) {
  const double F = coord(in, "drag.force", 0), Delta = coord(in, "scene.Delta", 20);
  if (coord(in, "scene.N_intruder", 2) == 1)
    return F < 0.03 ? steady(F, 0.0, 0.0, "stuck") : steady(F, 0.020, 0.001, "moving");
  if (Delta == 15)
    return F < 0.03 ? steady(F, 1e-4, 5e-5, "stuck") : steady(F, 0.010, 0.001, "moving");
  return F < 0.03 ? steady(F, 0.002, 0.0015, "creeping") : steady(F, 0.012, 0.001, "moving");
}

}  // namespace

TEST(Figures, RegisteredWithTheirOwnStyleKeys) {
  register_figures();
  for (const char* n : {"fig1", "fig2", "fig3", "fig4", "figA1"})
    EXPECT_NE(pipeline::find_stage(n), nullptr) << n;
  auto keys = [](const char* n) { return pipeline::find_stage(n)->keys(); };
  auto has = [](const std::vector<std::string>& k, const std::string& key) {
    return std::find(k.begin(), k.end(), key) != k.end();
  };
  EXPECT_TRUE(has(keys("fig2"), "fig2.axes"));
  EXPECT_TRUE(has(keys("fig2"), "figures.dpi"));
  EXPECT_FALSE(has(keys("fig4"), "fig2.axes"));  // a fig2 style change leaves fig4 alone
  EXPECT_TRUE(has(keys("fig3"), "fig3.force"));
  EXPECT_FALSE(has(keys("fig2"), "fig3.force"));
}

TEST(Figures, Fig2InputsAreEveryPointOfItsExperiments) {
  const io::Config cfg = config();
  auto in = fig2_stage().inputs(cfg);
  ASSERT_EQ(in.size(), 6u);  // 2 x 2 fig2_delta + 2 fig2_single; fig2_phi absent
  for (const auto& i : in) EXPECT_EQ(i.stage, "steady");
  EXPECT_EQ(in.back().name.substr(0, in.back().name.find('/')), "fig2_single");
  EXPECT_EQ(coord(in.back(), "scene.N_intruder", 0), 1.0);
  EXPECT_EQ(coord(in.back(), "drag.force", 0), 0.02);
}

TEST(Figures, Fig2TableOrdersSeriesFlagsStuckAndFitsEq4) {
  const io::Config cfg = config();
  pipeline::StageResult r = run_stage(fig2_stage(), cfg, fig2_input);
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), 6u);
  const auto& series = t["series"].values;
  const auto& delta = t["Delta"].values;
  const auto& F = t["F_drag"].values;
  // Series: Delta = 15d, Delta = 20d (ascending although the grid lists 20
  // first), then one intruder; forces ascending within a series.
  EXPECT_EQ(series, (std::vector<double>{0, 0, 1, 1, 2, 2}));
  EXPECT_EQ(delta[0], 15.0);
  EXPECT_EQ(delta[2], 20.0);
  EXPECT_TRUE(std::isnan(delta[4]));
  EXPECT_EQ(F, (std::vector<double>{0.02, 0.04, 0.02, 0.04, 0.02, 0.04}));
  EXPECT_EQ(t["N_intruder"].values[5], 1.0);
  // The stuck run keeps its measured V in the table but is drawn at 0.
  EXPECT_EQ(t["stuck"].values, (std::vector<double>{1, 0, 0, 0, 1, 0}));
  EXPECT_EQ(t["state"].values, (std::vector<double>{0, 2, 1, 2, 0, 2}));
  EXPECT_DOUBLE_EQ(t["V"].values[0], 1e-4);
  EXPECT_EQ(t["V_plotted"].values[0], 0.0);
  EXPECT_DOUBLE_EQ(t["V_plotted"].values[2], 0.002);
  EXPECT_EQ(t["F_drag"].unit, "k_n d");
  EXPECT_EQ(t["V"].unit, "d/sqrt(m/k_n)");
  EXPECT_EQ(r.data.dataset("table/V_error").unit, "d/sqrt(m/k_n)");

  // Eq. (4): c = (2/pi) phi Mm/(M+m) (D+d)/d^2 (14/9)(1 + e), e = exp(-pi)
  // for k_n = eta_n = 1 and a small-small pair; F_Y the midpoint of the
  // single intruder's bracket (0.02 stuck, 0.04 moving].
  const double e = std::exp(-M_PI);
  const double c = 2.0 / M_PI * 0.8 * (100.0 / 101.0) * 11.0 * (14.0 / 9.0) * (1.0 + e);
  EXPECT_NEAR(r.data.scalar("eq4/e_n"), 0.0432, 1e-4);
  EXPECT_NEAR(r.data.scalar("eq4/coefficient"), c, 1e-12 * c);
  EXPECT_DOUBLE_EQ(r.data.scalar("eq4/F_Y"), 0.03);
  EXPECT_EQ(r.data.attribute("eq4_F_Y_source"), "single intruder's bracket (0.02, 0.04]");
  const auto& lf = r.data.f64("eq4/F_drag");
  const auto& lv = r.data.f64("eq4/V");
  EXPECT_DOUBLE_EQ(lv.front(), 0.0);
  EXPECT_NEAR(lv.back(), std::sqrt((lf.back() - r.data.scalar("eq4/F_Y")) / c), 1e-12);
  // The line is in the curves table too, exported as fig2_curves.csv.
  const figures::Table curves = figures::Table::load(r.data, "curves");
  EXPECT_EQ(curves["F_drag"].values, lf);
  EXPECT_EQ(curves["V_eq4"].values, lv);
  const auto& ccsv = r.data.bytes("curves_csv");
  const std::string curves_text(ccsv.begin(), ccsv.end());
  EXPECT_EQ(curves_text.rfind("# fig2: ", 0), 0u);
  EXPECT_NE(curves_text.find("\nF_drag [k_n d],V_eq4 [d/sqrt(m/k_n)]\n"), std::string::npos);

  // CSV: three '#' lines saying what the figure was made from (its keys and
  // inputs), then the header with units, one line per row, NaN spelled out.
  const auto& csv = r.data.bytes("csv");
  const std::string all(csv.begin(), csv.end());
  EXPECT_EQ(all.rfind("# fig2: ", 0), 0u);
  EXPECT_NE(all.find("\n# keys: "), std::string::npos);
  EXPECT_NE(all.find("fig2.eq4_mass=\"small\""), std::string::npos);
  EXPECT_NE(all.find("\n# inputs (6): fig2_delta/"), std::string::npos);
  const std::string text = all.substr(all.find("\nseries,") + 1);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "series,N_intruder,Delta [d],phi,F_drag [k_n d],V [d/sqrt(m/k_n)],"
            "V_error [d/sqrt(m/k_n)],state,stuck,V_plotted [d/sqrt(m/k_n)],steady,max_time");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 7);
  // The coded state is written as its word; the artifact keeps the code
  // and the words, and the table loads back with them.
  EXPECT_NE(text.find("2,1,nan,0.8,0.04,0.02,0.001,moving,0,0.02,1,0\n"), std::string::npos);
  EXPECT_NE(text.find(",stuck,1,0,"), std::string::npos);
  EXPECT_EQ(r.data.attribute("table_levels_state"), "stuck,creeping,moving");
  EXPECT_EQ(figures::Table::load(r.data)["state"].levels,
            (std::vector<std::string>{"stuck", "creeping", "moving"}));
  // Every stuck row is flagged not steady and not ended on max_time; creeping rows ended on it.
  for (std::size_t i = 0; i < t["state"].values.size(); ++i) {
    if (t["state"].values[i] == 0) {
      EXPECT_EQ(t["steady"].values[i], 0.0);
      EXPECT_EQ(t["max_time"].values[i], 0.0);
    }
    if (t["state"].values[i] == 1) {
      EXPECT_EQ(t["max_time"].values[i], 1.0);
    }
  }
}

// Without a stuck-to-moving bracket of the single intruder there is no F_Y
// to draw Eq. (4) with: no line, rather than a fitted F_Y that the points it
// is judged by would set.
TEST(Figures, Fig2DrawsNoEq4LineWithoutABracket) {
  const io::Config cfg = config(300, "[0.04]");
  pipeline::StageResult r = run_stage(fig2_stage(), cfg, fig2_input);
  EXPECT_TRUE(std::isnan(r.data.scalar("eq4/F_Y")));
  EXPECT_FALSE(r.data.has("eq4/F_drag"));
  EXPECT_NE(r.data.attribute("eq4_F_Y_source").find("no line drawn"), std::string::npos);
}

TEST(Figures, Fig2PngHasItsSizeIsDeterministicAndShowsTheMarkers) {
  const io::Config cfg = config();
  pipeline::StageResult a = run_stage(fig2_stage(), cfg, fig2_input);
  pipeline::StageResult b = run_stage(fig2_stage(), cfg, fig2_input);
  EXPECT_EQ(a.data.bytes("png"), b.data.bytes("png"));
  EXPECT_EQ(a.data.bytes("csv"), b.data.bytes("csv"));
  // The PNG says what it was made from in iTXt chunks; the PDF and SVG too.
  const auto& png = a.data.bytes("png");
  const std::string png_text(png.begin(), png.end());
  EXPECT_NE(png_text.find("iTXt"), std::string::npos);
  EXPECT_NE(png_text.find("granudrag:keys"), std::string::npos);
  EXPECT_NE(png_text.find("fig2.eq4_mass=\"small\""), std::string::npos);
  const auto& svg = a.data.bytes("svg");
  EXPECT_NE(std::string(svg.begin(), svg.end()).find("<desc>fig2: "), std::string::npos);
  render::Image im = render::decode_png(a.data.bytes("png"));
  EXPECT_EQ(im.width, 1020);   // 3.4 in x 300 dpi
  EXPECT_EQ(im.height, 1440);  // 4.8 in x 300 dpi
  PlotFrame f = PlotFrame::load(a.data, "fv");
  // The force axis spans the data with a margin, not from 0.
  EXPECT_GT(f.x_lo, 0.01);
  EXPECT_LT(f.x_lo, 0.02);
  // Delta = 15d series: vermillion circles (its style in every profile).
  // Moving point: an open circle whose outline lies within the marker's half
  // size (4.2 pt = 17.5 px).
  EXPECT_LT(nearest_color(im, f.pixel(0.04, 0.010), 9, render::colors::red), 40.0);
  // Its stuck point: a filled circle at V = 0, beside the single intruder's
  // (both stuck at 0.02, spread by 0.7% of the axis).
  EXPECT_LT(nearest_color(im, f.pixel(0.02, 0.0), 5, render::colors::red), 40.0);
  // Delta = 20d (green triangles) at (0.04, 0.012); one intruder (black) at (0.04, 0.02).
  EXPECT_LT(nearest_color(im, f.pixel(0.04, 0.012), 9, render::colors::green), 40.0);
  EXPECT_LT(nearest_color(im, f.pixel(0.04, 0.020), 9, render::colors::black), 40.0);
  // Empty data area stays white.
  EXPECT_LT(nearest_color(im, f.pixel(0.03, 0.009), 0, render::colors::white), 1.0);
}

TEST(Figures, Fig4TableFitAndDpi) {
  auto make = [](const pipeline::StageInput& in) {
    const double mu = coord(in, "bottom.mu_b", 0);
    return mu == 0.2 ? yield(0.018, 0.020) : yield(0.009, 0.0105);
  };
  const io::Config cfg = config();
  pipeline::StageResult r = run_stage(fig4_stage(), cfg, make);
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t["mu_b"].values, (std::vector<double>{0.1, 0.2}));  // sorted by mu_b
  EXPECT_DOUBLE_EQ(t["F_Y"].values[1], 0.019);
  EXPECT_DOUBLE_EQ(t["F_Y_over_mu_b_m_g"].values[1], 0.019 / (0.2 * 1e-4));
  EXPECT_EQ(t["F_Y"].unit, "k_n d");
  EXPECT_EQ(t["probes"].values[0], 3.0);
  const double g = 1e-4;
  const double slope = (0.1 * g * 0.00975 + 0.2 * g * 0.019) / (0.01 * g * g + 0.04 * g * g);
  EXPECT_NEAR(r.data.scalar("fit_slope"), slope, 1e-9 * slope);

  render::Image im = render::decode_png(r.data.bytes("png"));
  EXPECT_EQ(im.width, 1020);
  EXPECT_EQ(im.height, 1320);  // 4.4 in: F_Y, then the ratio
  PlotFrame f = PlotFrame::load(r.data, "fy");
  EXPECT_LT(nearest_color(im, f.pixel(0.2, 0.019), 10, render::colors::blue), 40.0);
  EXPECT_LT(nearest_color(im, f.pixel(0.1, 0.00975), 10, render::colors::blue), 40.0);
  // The dashed paper line passes through 9.2e2 mu_b g; our fit (vermilion) through slope mu_b g.
  EXPECT_LT(nearest_color(im, f.pixel(0.15, slope * 0.15 * g), 3, render::colors::red), 60.0);
  // (b): the ratio 0.019 / (0.2 g) = 950 with its bracket's ends 900 and 1000
  // (caps in blue), the fit's slope as a level line.
  PlotFrame q = PlotFrame::load(r.data, "ratio");
  EXPECT_LT(nearest_color(im, q.pixel(0.2, 950.0), 10, render::colors::blue), 40.0);
  EXPECT_LT(nearest_color(im, q.pixel(0.2, 1000.0), 2, render::colors::blue), 60.0);
  EXPECT_LT(nearest_color(im, q.pixel(0.2, 900.0), 2, render::colors::blue), 60.0);
  EXPECT_LT(nearest_color(im, q.pixel(0.15, slope), 3, render::colors::red), 60.0);

  // Half the dpi: half the pixels, same layout in points.
  pipeline::StageResult h = run_stage(fig4_stage(), config(150), make);
  render::Image hi = render::decode_png(h.data.bytes("png"));
  EXPECT_EQ(hi.width, 510);
  EXPECT_EQ(hi.height, 660);
  // The same table; only the '#' line with the keys names the other dpi.
  auto table_part = [](const std::vector<std::uint8_t>& b) {
    const std::string t(b.begin(), b.end());
    return t.substr(t.find("\nmu_b,") + 1);
  };
  EXPECT_EQ(table_part(h.data.bytes("csv")), table_part(r.data.bytes("csv")));
}

TEST(Figures, ExportsArePngPdfSvgAndCsvOfTheArtifact) {
  const io::Config cfg = config();
  pipeline::StageResult r = run_stage(fig2_stage(), cfg, fig2_input);
  auto files = fig2_stage().exports(r.data);
  ASSERT_EQ(files.size(), 5u);  // with the Eq. (4) line: its curves CSV
  EXPECT_EQ(files[0].name, "fig2.png");
  EXPECT_EQ(files[1].name, "fig2.pdf");
  EXPECT_EQ(files[2].name, "fig2.svg");
  EXPECT_EQ(files[3].name, "fig2.csv");
  EXPECT_EQ(files[4].name, "fig2_curves.csv");
  EXPECT_EQ(files[4].contents, r.data.bytes("curves_csv"));
  EXPECT_EQ(files[0].contents, r.data.bytes("png"));
  const auto& pdf = files[1].contents;
  const auto& svg = files[2].contents;
  EXPECT_EQ(std::string(pdf.begin(), pdf.begin() + 5), "%PDF-");
  EXPECT_NE(std::string(svg.begin(), svg.end()).find("<svg"), std::string::npos);
  EXPECT_TRUE(fig2_stage().has_exports());
}

namespace granudrag::figures {
namespace {

// The lift figure: the mean of the two intruders' lifts over F_drag, errors
// added linearly; the single intruder (no lift) left out.
TEST(Figures, LiftFigureAveragesTheOuterIntrudersAndLeavesOutOneIntruder) {
  auto make = [](const pipeline::StageInput& in) {
    io::ArtifactData d = fig2_input(in);
    const double F = coord(in, "drag.force", 0), Delta = coord(in, "scene.Delta", 20);
    // Delta = 15d repulsive, 20d attractive; upper and lower differ.
    const double sign = Delta == 15 ? -1.0 : 1.0;
    d.put("lift", {sign * 0.10 * F, sign * 0.06 * F}, "k_n d", "");
    d.put("lift_error", {0.01 * F, 0.03 * F}, "k_n d", "");
    return d;
  };
  pipeline::StageResult r = run_stage(figlift_stage(), config(), make);
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), 4u);  // 2 Delta x 2 forces; the single intruder has no lift
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double F = t["F_drag"].values[i];
    const double sign = t["Delta"].values[i] == 15 ? -1.0 : 1.0;
    EXPECT_NEAR(t["lift"].values[i], sign * 0.08 * F, 1e-15);
    EXPECT_NEAR(t["lift_error"].values[i], 0.02 * F, 1e-15);
    EXPECT_NEAR(t["lift_over_F"].values[i], sign * 0.08, 1e-12);
    EXPECT_EQ(t["N_intruder"].values[i], 2.0);
  }
  // Delta = 15d (vermillion circles) below zero at F = 0.04, Delta = 20d
  // (green triangles) above it.
  render::Image im = render::decode_png(r.data.bytes("png"));
  PlotFrame f = PlotFrame::load(r.data, "lift");
  EXPECT_LT(nearest_color(im, f.pixel(0.04, -0.08), 9, render::colors::red), 40.0);
  EXPECT_LT(nearest_color(im, f.pixel(0.04, 0.08), 9, render::colors::green), 40.0);
}

}  // namespace
}  // namespace granudrag::figures

namespace granudrag::figures {
namespace {

// The V(t) sheet: window means of the lead intruder's speed over its run,
// flagged where the steady V averages. A pair that moves at 0.01 d/t0 for
// 400 t0 and 0.03 d/t0 after: the windows read 0.01, then 0.03.
TEST(Figures, VtSheetAveragesTheRunInWindows) {
  auto make = [](const pipeline::StageInput& in) {
    const bool is_drag = in.name.rfind("drag:", 0) == 0;
    io::ArtifactData d = fig2_input(in);
    if (!is_drag) {
      d.put_scalar("duration", 1000.0, "sqrt(m/k_n)", "");
      d.put_scalar("transient", 500.0, "sqrt(m/k_n)", "");
      return d;
    }
    io::ArtifactData drag;
    std::vector<double> t, x;
    for (int i = 0; i <= 1000; ++i) {
      t.push_back(double(i));
      const double xi = i <= 400 ? 0.01 * i : 4.0 + 0.03 * (i - 400);
      x.push_back(xi);  // lead intruder
      x.push_back(xi);  // the other one
    }
    drag.put("time", t, "sqrt(m/k_n)", "");
    drag.put("intruder_x", x, "d", "", {1001, 2});
    return drag;
  };
  pipeline::StageResult r = run_stage(figvt_stage(), config(), make);
  Table t = Table::load(r.data);
  ASSERT_EQ(t.rows(), 6u * 40u);  // 6 points, 40 windows each (figvt.windows)
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const double tm = t["t"].values[i], v = t["V_window"].values[i];
    if (tm < 390) {
      EXPECT_NEAR(v, 0.01, 1e-12) << tm;
    } else if (tm > 410) {
      EXPECT_NEAR(v, 0.03, 1e-12) << tm;
    }
    EXPECT_EQ(t["in_average"].values[i], tm >= 500 ? 1.0 : 0.0);
  }
}

}  // namespace
}  // namespace granudrag::figures
