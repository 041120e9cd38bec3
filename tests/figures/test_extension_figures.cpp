// The figures of the extensions study (figbox, figgap) from small synthetic
// artifacts: the aggregates behind them first (means, standard errors,
// widths, signs), then a marker where the data puts it, then the
// invariant that refuses a contact network which does not add up.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "figure_test_support.h"
#include "figures/figure_stage.h"
#include "figures/figures.h"
#include "model/parameters.h"
#include "pipeline/graph.h"

namespace granudrag::figures {
namespace {

using granudrag::testing::coord;
using granudrag::testing::nearest_color;
using granudrag::testing::run_stage;

io::Config parse(const std::string& text) {
  return io::parse_config(text, "test.yaml", model::paper_schema());
}

// The row of `table` where every named column has the given value.
std::size_t row_of(const Table& t, const std::map<std::string, double>& where) {
  for (std::size_t i = 0; i < t.rows(); ++i) {
    bool all = true;
    for (const auto& [c, v] : where) all = all && t[c].values[i] == v;
    if (all) return i;
  }
  ADD_FAILURE() << "no such row";
  return 0;
}

// ------------------------------------------------------------------ figbox

const char* kBoxConfig = R"(
figures:
  dpi: 100
experiments:
  box_yield_nu:
    target: yield
    fixed:
      scene: {Delta: 15.0}
    grid:
      scene.N: [4000, 16000]
      pack.seed: [1, 2]
  box_yield_ly124:
    target: yield
    fixed:
      scene: {Delta: 15.0, N: 8000, aspect_ratio: 0.75}
  box_steady_nu:
    target: steady
    fixed:
      scene: {Delta: 15.0}
    grid:
      scene.N: [4000]
      drag.force: [0.03]
      pack.seed: [1, 2]
)";

// Boxes: N = 4000 -> 62 x 93, 16000 -> 124 x 186, (8000, 0.75) -> 124 x 93;
// disks split evenly. F_Y per intruder: 0.019 / 0.021 at N = 4000 (seeds
// 1, 2), 0.030 / 0.034 at 16000, 0.024 in the Ly-fixed box (one seed,
// bracket +-0.001). Steady runs: V = 0.010 / 0.012; the final snapshot's
// bed carries momentum 5 m d/t0 (seed 1) and 7 (seed 2) with V = 0.01.
io::ArtifactData box_input(const pipeline::StageInput& in) {
  const double N = coord(in, "scene.N", 4000), seed = coord(in, "pack.seed", 1);
  const double nu = coord(in, "scene.aspect_ratio", 1.5);
  const double lx = N == 4000 ? 62.0 : 124.0, ly = nu == 0.75 ? 93.0 : 1.5 * lx;
  io::ArtifactData d;
  if (in.name.rfind("size:", 0) == 0) {
    d.put_scalar("Lx", lx, "d", "");
    d.put_scalar("Ly", ly, "d", "");
    d.put_scalar_int("n_small", std::int64_t(N / 2), "1", "");
    d.put_scalar_int("n_large", std::int64_t(N / 2), "1", "");
    return d;
  }
  if (in.name.rfind("yield:", 0) == 0) {
    double F = N == 4000 ? 0.019 : 0.030;
    if (nu == 0.75) F = 0.024;
    if (seed == 2) F += 0.002 * (N == 4000 ? 1.0 : 2.0);
    d.put_scalar("F_lo", F - 0.001, "k_n d", "");
    d.put_scalar("F_hi", F + 0.001, "k_n d", "");
    d.put_scalar("F_Y", F, "k_n d", "");
    d.set_attribute("status", "done");
    return d;
  }
  if (in.name.rfind("steady:", 0) == 0) {
    d.put_scalar("F_drag", 0.03, "k_n d", "");
    d.put_scalar("V", seed == 1 ? 0.010 : 0.012, "d/sqrt(m/k_n)", "");
    d.put_scalar("V_error", 0.001, "d/sqrt(m/k_n)", "");
    d.set_attribute("state", "moving");
    d.set_attribute("quality", "steady");
    d.set_attribute("stop_reason", "converged");
    return d;
  }
  // drag: two intruders at V = 0.01 and one mobile disk of mass 1.
  const double p = seed == 1 ? 5.0 : 7.0;
  d.put("final_state/x", {0.0, 0.0, 20.0}, "d", "");
  d.put("final_state/y", {-7.5, 7.5, 0.0}, "d", "");
  d.put("final_state/vx", {0.01, 0.01, p}, "d/sqrt(m/k_n)", "");
  d.put("final_state/radius", {5.0, 5.0, 0.5}, "d", "");
  d.put("final_state/mass", {100.0, 100.0, 1.0}, "m", "");
  d.put_int("final_state/kind", {2, 2, 0}, "1", "");
  d.put_scalar("final_state/lx", lx, "d", "");
  d.put_scalar("final_state/ly", ly, "d", "");
  return d;
}

TEST(ExtensionFigures, BoxFigureAveragesPackingsPerBoxAndFamily) {
  const io::Config cfg = parse(kBoxConfig);
  pipeline::StageResult r = run_stage(figbox_stage(), cfg, box_input);
  const double unit = 0.2 * 1e-4;  // mu_b m g of the paper
  const Table agg = Table::load(r.data, "curves");
  // F_Y / (mu_b m g) at Lx = 124, nu fixed: (0.030, 0.034) -> mean 1600,
  // standard error 0.002 / unit = 100.
  std::size_t i = row_of(agg, {{"family", 0}, {"quantity", 0}, {"Lx", 124}});
  EXPECT_NEAR(agg["mean"].values[i], 0.032 / unit, 1e-9);
  EXPECT_NEAR(agg["error"].values[i], 0.002 / unit, 1e-9);
  EXPECT_EQ(agg["packings"].values[i], 2.0);
  // The Ly-fixed box at Lx = 124 has one packing: the half bracket, 50.
  i = row_of(agg, {{"family", 1}, {"quantity", 0}, {"Lx", 124}});
  EXPECT_NEAR(agg["mean"].values[i], 0.024 / unit, 1e-9);
  EXPECT_NEAR(agg["error"].values[i], 0.001 / unit, 1e-9);
  // The base box (N = 4000, nu = 1.5) belongs to both families.
  for (double fam : {0.0, 1.0}) {
    i = row_of(agg, {{"family", fam}, {"quantity", 0}, {"Lx", 62}});
    EXPECT_NEAR(agg["mean"].values[i], 0.020 / unit, 1e-9);
  }
  // Strip width from F_Y: M = F_Y / (mu_b g) over rho Lx, rho the mobile
  // mass (2000 + 1.96 * 2000) over 62 * 93 - 2 * 25 pi.
  const double rho = (2000.0 + 1.96 * 2000.0) / (62.0 * 93.0 - 50.0 * std::numbers::pi);
  i = row_of(agg, {{"family", 0}, {"quantity", 1}, {"Lx", 62}});
  EXPECT_NEAR(agg["mean"].values[i], 0.020 / unit / (rho * 62.0), 1e-9);
  // Carried strip: momentum 5 and 7 over V = 0.01 -> 500 and 700 m, over
  // rho Lx of the snapshot (one mobile disk: rho = 1 / (62 * 93 - 50 pi)).
  const double rho_snap = 1.0 / (62.0 * 93.0 - 50.0 * std::numbers::pi);
  i = row_of(agg, {{"family", 0}, {"quantity", 2}, {"Lx", 62}});
  EXPECT_NEAR(agg["mean"].values[i], 600.0 / (rho_snap * 62.0), 1e-6);
  EXPECT_NEAR(agg["error"].values[i], 100.0 / (rho_snap * 62.0), 1e-6);
  // V at Lx = 62: mean 0.011 +- 0.001.
  i = row_of(agg, {{"family", 0}, {"quantity", 3}, {"Lx", 62}});
  EXPECT_NEAR(agg["mean"].values[i], 0.011, 1e-15);
  EXPECT_NEAR(agg["error"].values[i], 0.001, 1e-15);
  // The per-run table: 4 + 1 searches, 2 runs, the base box's 4 rows twice
  // (once per family).
  EXPECT_EQ(Table::load(r.data).rows(), 5u + 2u + 4u);
  // The nu-fixed mean at Lx = 124 is a blue circle where the data puts it
  // (drawn 3% left of Lx, the families side by side).
  const render::Image im = render::decode_png(r.data.bytes("png"));
  const PlotFrame f = PlotFrame::load(r.data, "yield");
  EXPECT_LT(nearest_color(im, f.pixel(124.0 * 0.97, 0.032 / unit), 4, render::colors::blue), 40.0);
}

// ------------------------------------------------------------------ figgap

const char* kGapConfig = R"(
figures:
  dpi: 100
experiments:
  gap_rigid:
    target: steady
    grid:
      scene.Delta: [11.0, 20.0]
      drag.force: [0.03]
      pack.seed: [1, 2]
  gap_independent:
    target: steady
    fixed:
      intruder: {motion: independent}
    grid:
      scene.Delta: [11.0]
      drag.force: [0.03]
)";

// Lift per intruder: Delta = 11 -> -0.3 F and -0.2 F (seeds 1, 2),
// Delta = 20 -> +0.1 F and +0.12 F; run errors 0.01 F. The final network:
// one disk in the gap pushing each intruder outward by `in`, one on the
// outer face of each pushing it inward by `out`.
io::ArtifactData gap_input(const pipeline::StageInput& in, bool broken) {
  const double Delta = coord(in, "scene.Delta", 20), seed = coord(in, "pack.seed", 1);
  const double F = 0.03;
  const double lift = Delta == 11 ? (seed == 1 ? -0.3 : -0.2) * F : (seed == 1 ? 0.1 : 0.12) * F;
  io::ArtifactData d;
  if (in.name.rfind("steady:", 0) == 0) {
    d.put_scalar("F_drag", F, "k_n d", "");
    d.put_scalar("V", 0.02, "d/sqrt(m/k_n)", "");
    d.put_scalar("V_error", 0.001, "d/sqrt(m/k_n)", "");
    d.put("lift", {lift, lift}, "k_n d", "");
    d.put("lift_error", {0.01 * F, 0.01 * F}, "k_n d", "");
    d.set_attribute("state", "moving");
    d.set_attribute("quality", "steady");
    d.set_attribute("stop_reason", "converged");
    return d;
  }
  const double h = 0.5 * Delta, push_in = 0.02, push_out = push_in + lift;
  d.put("particles/x", {0.0, 0.0, 0.0, 0.0, 0.0}, "d", "");
  d.put("particles/y", {-h, h, 0.0, -h - 5.45, h + 5.45}, "d", "");
  d.put("particles/vx", {0.02, 0.02, 0.0, 0.0, 0.0}, "d/sqrt(m/k_n)", "");
  d.put("particles/radius", {5.0, 5.0, 0.5, 0.5, 0.5}, "d", "");
  d.put_int("particles/kind", {2, 2, 0, 0, 0}, "1", "");
  d.put_scalar("lx", 62.0, "d", "");
  d.put_scalar("ly", 93.0, "d", "");
  // Forces on i: the lower intruder (0) is pushed down by the gap disk and
  // up by the disk below it; the upper (1) the other way round.
  d.put_int("contacts/i", {0, 1, 0, 1}, "1", "");
  d.put_int("contacts/j", {2, 2, 3, 4}, "1", "");
  d.put("contacts/fx", {0.0, 0.0, 0.0, 0.0}, "k_n d", "");
  d.put("contacts/fy", {-push_in, push_in, push_out, -push_out}, "k_n d", "");
  const double engine = push_out - push_in + (broken ? 1e-3 : 0.0);
  d.put("intruder_fy", {engine, -engine}, "k_n d", "");
  return d;
}

TEST(ExtensionFigures, GapFigureSignsTheLiftAndSplitsItIntoFaces) {
  const io::Config cfg = parse(kGapConfig);
  pipeline::StageResult r = run_stage(
      figgap_stage(), cfg, [](const pipeline::StageInput& in) { return gap_input(in, false); });
  const Table agg = Table::load(r.data, "curves");
  // Rigid, gap 1 d: L/F = (-0.3, -0.2) -> -0.25 +- 0.05: repulsive (code 0).
  std::size_t i = row_of(agg, {{"motion", 0}, {"gap", 1.0}});
  EXPECT_NEAR(agg["lift_over_F"].values[i], -0.25, 1e-12);
  EXPECT_NEAR(agg["lift_over_F_error"].values[i], 0.05, 1e-12);
  EXPECT_EQ(agg["lift_sign"].values[i], 0.0);
  // Faces: inner push 0.02 / F, outer (0.02 + L) / F; their difference is L.
  EXPECT_NEAR(agg["inner_push_over_F"].values[i], 0.02 / 0.03, 1e-12);
  EXPECT_NEAR(agg["lift_final_over_F"].values[i], -0.25, 1e-12);
  // Rigid, gap 10 d: (0.1, 0.12) -> 0.11 +- 0.01: attractive (code 2).
  i = row_of(agg, {{"motion", 0}, {"gap", 10.0}});
  EXPECT_NEAR(agg["lift_over_F"].values[i], 0.11, 1e-12);
  EXPECT_EQ(agg["lift_sign"].values[i], 2.0);
  // Independent, one packing: -0.3 +- the run's own 0.01: repulsive.
  i = row_of(agg, {{"motion", 1}, {"gap", 1.0}});
  EXPECT_NEAR(agg["lift_over_F_error"].values[i], 0.01, 1e-12);
  EXPECT_EQ(agg["lift_sign"].values[i], 0.0);
  // The gap region of Delta = 11 holds the one gap disk: phi = (pi/4) /
  // (11 * 10 - 25 pi), to the grid's 1%.
  const Table t = Table::load(r.data);
  const std::size_t k = row_of(t, {{"motion", 0}, {"gap", 1.0}, {"pack_seed", 1}});
  const double phi = 0.25 * std::numbers::pi / (110.0 - 25.0 * std::numbers::pi);
  EXPECT_NEAR(t["gap_packing_fraction"].values[k], phi, 0.01 * phi);
  // The repulsive point is a red down triangle in the rigid sign map.
  const render::Image im = render::decode_png(r.data.bytes("png"));
  const PlotFrame f = PlotFrame::load(r.data, "sign_rigid");
  EXPECT_LT(nearest_color(im, f.pixel(1.0, 0.03), 4, render::colors::red), 40.0);
  EXPECT_LT(nearest_color(im, f.pixel(10.0, 0.03), 4, render::colors::blue), 40.0);
}

TEST(ExtensionFigures, GapFigureRefusesANetworkThatDoesNotAddUpToTheForce) {
  const io::Config cfg = parse(kGapConfig);
  EXPECT_THROW(run_stage(figgap_stage(), cfg,
                         [](const pipeline::StageInput& in) { return gap_input(in, true); }),
               std::runtime_error);
}

}  // namespace
}  // namespace granudrag::figures

namespace granudrag::figures {
namespace {

bool has_task(const pipeline::TaskGraph& g, const std::string& stage) {
  for (const auto& t : g.tasks())
    if (t->stage->name() == stage) return true;
  return false;
}

// A profile's `targets:` list is what a run without --target computes; the
// study's figures stay out of a config that lacks the study.
TEST(ExtensionFigures, TheProfileNamesItsTargetsAndOtherProfilesLeaveTheStudyOut) {
  register_figures();
  const io::Config study = parse(std::string("targets: [figgap]\n") + kGapConfig);
  const pipeline::TaskGraph g = pipeline::TaskGraph::build(study, {});
  EXPECT_TRUE(has_task(g, "figgap"));
  EXPECT_TRUE(has_task(g, "contacts"));
  EXPECT_FALSE(has_task(g, "fig2"));
  EXPECT_FALSE(has_task(g, "figbox"));
  // A named target still wins over the list.
  EXPECT_TRUE(has_task(pipeline::TaskGraph::build(study, {"fig2"}), "fig2"));

  // No list, no study: every figure but the study's two.
  const io::Config paper = parse("figures:\n  dpi: 100\n");
  const pipeline::TaskGraph all = pipeline::TaskGraph::build(paper, {});
  EXPECT_TRUE(has_task(all, "fig2"));
  EXPECT_FALSE(has_task(all, "figgap"));
  EXPECT_FALSE(has_task(all, "figbox"));

  // An unknown name in the list is refused with the line that gave it.
  const io::Config typo = parse("figures:\n  dpi: 100\ntargets: [figgapp]\n");
  try {
    pipeline::TaskGraph::build(typo, {});
    ADD_FAILURE() << "an unknown target was accepted";
  } catch (const pipeline::UnknownTarget& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test.yaml:3"), std::string::npos) << what;
    EXPECT_NE(what.find("did you mean 'figgap'"), std::string::npos) << what;
  }
  // A malformed list is a config error.
  EXPECT_THROW(parse("targets: figgap\n"), io::ConfigError);
  EXPECT_THROW(parse("targets: []\n"), io::ConfigError);
}

}  // namespace
}  // namespace granudrag::figures
