// The stress and fit stages: the ci profile's stress_fields experiment
// through the real task graph (Eq. (6) domain check, the fit's surface round
// trip and conditioning, lift from the traction against the direct contact
// sum, byte-identical artifacts on 1 and 2 threads, refusal of a singular
// fit), and the coarse-grained stress of single static DEM contacts against
// hand calculations.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include "analysis/airy_fit.h"
#include "analysis/coarse_grain.h"
#include "dem/dem.h"
#include "pipeline/dem_bridge.h"
#include "pipeline/runner.h"
#include "test_support.h"

using namespace granudrag;
using granudrag::testing::TempDir;
namespace fs = std::filesystem;

namespace {

using granudrag::testing::ci_config;
using granudrag::testing::slurp;

pipeline::RunSummary run_graph_in(pipeline::TaskGraph& g, const fs::path& cache, int threads) {
  return granudrag::testing::run_quietly(g, cache, 1, {}, threads);
}

const pipeline::Task* task_of(const pipeline::TaskGraph& g, const std::string& stage) {
  for (const auto& t : g.tasks())
    if (t->stage->name() == stage) return t.get();
  return nullptr;
}

}  // namespace

// ctest runs every TEST in its own process, so the ci graph is run once per
// thread count here and every check on it lives in this one test.
TEST(StressFit, CiStressFieldsExperimentThroughTheGraph) {
  TempDir a, b;
  auto graph = pipeline::TaskGraph::build(ci_config(), {"stress_fields"});
  ASSERT_TRUE(run_graph_in(graph, a.path, 1).ok());
  pipeline::ArtifactStore store(a.path);
  const pipeline::Task* stress_task = task_of(graph, "stress");
  const pipeline::Task* fit_task = task_of(graph, "fit");
  ASSERT_TRUE(stress_task && fit_task);
  auto stress = store.load("stress", stress_task->key);
  auto fitted = store.load("fit", fit_task->key);
  ASSERT_TRUE(stress && fitted);

  {
    SCOPED_TRACE("one drag chain per seed");
    // size + 2 seeds' drag runs in the manifest; two distinct drag tasks.
    EXPECT_EQ(stress_task->inputs.size(), 3u);
    int drags = 0;
    for (const auto& t : graph.tasks()) drags += t->stage->name() == "drag";
    EXPECT_EQ(drags, 2);
    EXPECT_NE(stress_task->inputs.at("drag_seed0")->key, stress_task->inputs.at("drag_seed1")->key);
  }
  {
    SCOPED_TRACE("domain integral = Eq. (6) box average");
    const auto& rel_c = stress->f64("check/rel_error_contact");
    const auto& rel = stress->f64("check/rel_error");
    ASSERT_EQ(rel.size(), 2u);
    for (std::size_t s = 0; s < rel.size(); ++s) {
      // Contact parts: exact up to the kernel truncation exp(-16) = 1.1e-7.
      EXPECT_LT(rel_c[s], 1e-6) << "seed " << s;
      // With the kinetic part (fluctuation about the local mean velocity).
      EXPECT_LT(rel[s], 1e-4) << "seed " << s;
    }
    // The box is compressed: positive mean pressure in Eq. (6).
    const auto& eq6 = stress->f64("check/eq6_box_average");
    EXPECT_GT(eq6[0] + eq6[3], 0.0);
    // The intruder interiors carry a visible part of the branch sum (so the
    // check covers the contact-point truncation, not only the kernel).
    const auto& in = stress->f64("check/intruder_interior");
    EXPECT_GT(std::fabs(in[0]) + std::fabs(in[3]), 1e-3 * (std::fabs(eq6[0]) + std::fabs(eq6[3])));
  }
  {
    SCOPED_TRACE("a static scene: every seed held still over its window");
    const auto& st = stress->i64("seed/static");
    const auto& drift = stress->f64("seed/intruder_drift");
    ASSERT_EQ(st.size(), 2u);
    for (std::size_t s = 0; s < st.size(); ++s) {
      EXPECT_EQ(st[s], 1) << "seed " << s;
      EXPECT_LE(drift[s], stress->scalar("drift_tolerance")) << "seed " << s;
    }
    EXPECT_EQ(stress->scalar_int("seeds"), 2);
  }
  {
    SCOPED_TRACE("rings of growing radius recover the contact force as the kernel predicts");
    // The bulk field's traction on a ring r outside the surface carries the
    // share of each contact force that the kernel (w = 2 d) centred at the
    // contact point puts inside the ring. That share is computed here by a
    // 2D midpoint quadrature of the kernel, not by the stage's function.
    const auto& off = stress->f64("rings/offset");
    const auto& rfx = stress->f64("rings/fx");
    const auto& fx = stress->f64("forces/fx");
    const double w = 2.0, R = 5.0;
    auto share = [&](double radius) {
      const int n = 800;
      const double h = 2.0 * radius / n;
      double m = 0.0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double x = -radius + (i + 0.5) * h, y = -radius + (j + 0.5) * h;
          if (x * x + y * y <= radius * radius)
            m += std::exp(-((x - R) * (x - R) + y * y) / (w * w)) / (std::numbers::pi * w * w) * h *
                 h;
        }
      return m;
    };
    ASSERT_EQ(rfx.size(), 2 * off.size());
    double last = 0.0;
    for (std::size_t r = 0; r < off.size(); ++r) {
      const double predicted = share(R + off[r]);
      for (int k = 0; k < 2; ++k) {
        const double ratio = rfx[k * off.size() + r] / fx[k];
        // The bottom friction of the disks between the surface and the ring
        // (mu_b m g ~ 2e-5 to 4e-5 each) is the rest.
        EXPECT_NEAR(ratio, predicted, 0.04) << "intruder " << k << " ring " << off[r] << " d";
      }
      EXPECT_GT(predicted, last);
      last = predicted;
    }
    EXPECT_LT(share(R + 0.5), 0.65);  // the old ring at 0.5 d carried ~0.58 of the force
    EXPECT_GT(share(R + 5.0), 0.99);
  }
  {
    SCOPED_TRACE("fit: force balances, round trip, conditioning, amplitudes, lift");
    const io::ArtifactData& f = *fitted;
    // Round trip on the surface: the Airy stress of X reproduces Sigma_surf.
    EXPECT_LT(f.scalar("roundtrip_rel_error"), 1e-8);
    EXPECT_LT(f.scalar("residual"), 1e-10);
    // Column equilibration: cond2 ~ 1.3e7 before, ~ 39 after at Delta = 20 d.
    EXPECT_GT(f.scalar("cond"), 1e6);
    EXPECT_LT(f.scalar("cond_scaled"), 100.0);
    EXPECT_EQ(f.scalar_int("rank"), 35);
    const double F = stress->scalar("F_drag");
    EXPECT_DOUBLE_EQ(f.f64("X_two_term")[0], -F / std::numbers::pi);
    EXPECT_DOUBLE_EQ(f.f64("X_two_term")[20], F / std::numbers::pi);
    // The contact forces: each intruder resists the pull; together they
    // carry 2 F_drag less the little bottom friction on the intruders.
    const auto& fx = stress->f64("forces/fx");
    const auto& fy = stress->f64("forces/fy");
    EXPECT_LT(fx[0], 0.0);
    EXPECT_LT(fx[1], 0.0);
    EXPECT_NEAR(fx[0] + fx[1], -2.0 * F, 0.05 * F);
    // Force balance of what the fit is fed and of what it returns.
    const double th = std::sqrt((20.0 - 10.0) / (20.0 + 10.0));  // tanh(rho0/2)
    for (const char* g : {"lower/", "upper/"}) {
      const int k = std::string(g) == "upper/" ? 1 : 0;
      const auto& direct = f.f64(std::string(g) + "force/direct");
      const auto& surface = f.f64(std::string(g) + "force/surface");
      EXPECT_DOUBLE_EQ(direct[0], fx[k]);
      EXPECT_DOUBLE_EQ(direct[1], fy[k]);
      const double mag = std::hypot(direct[0], direct[1]);
      EXPECT_LT(std::hypot(surface[0] - direct[0], surface[1] - direct[1]), 0.01 * mag) << g;
      const auto& X = f.f64(std::string(g) + "X");
      // E + G carries the x force, F the y force (mirrored for the lower).
      EXPECT_NEAR(2.0 * std::numbers::pi * th * (X[0] + X[2]), direct[0], 0.02 * mag) << g;
      EXPECT_NEAR(-2.0 * std::numbers::pi * X[1], k == 1 ? direct[1] : -direct[1], 0.02 * mag) << g;
      // In units of the own load, E sits near the force-consistent -0.866
      // when G is small.
      EXPECT_NEAR(f.f64(std::string(g) + "E_over_load_pi")[0], -1.0 / (2.0 * th), 0.15) << g;
    }
    EXPECT_NEAR(f.scalar("E_consistent_over_load_pi"), -std::sqrt(3.0) / 2.0, 1e-12);
    // Both intruders compress the bed in front: E < 0, B1 > 0.
    EXPECT_LT(f.f64("mean/E_over_F_pi")[0], 0.0);
    EXPECT_GT(f.f64("mean/B1_over_F_pi")[0], 0.0);
    // The lift from the fed series is the direct one (attraction positive).
    const auto& ls = f.f64("lift/surface");
    const auto& ld = f.f64("lift/direct");
    for (int k = 0; k < 2; ++k) EXPECT_NEAR(ls[k], ld[k], 0.01 * std::hypot(fx[k], fy[k])) << k;
    EXPECT_DOUBLE_EQ(ld[0], fy[0]);
    EXPECT_DOUBLE_EQ(ld[1], -fy[1]);
    // Amplitudes: finite, and both models are larger behind the pair than
    // the bed's stress there (it carries little behind the intruders).
    const auto& lam = f.f64("lambda/value");
    ASSERT_EQ(lam.size(), 12u);
    for (double l : lam) EXPECT_TRUE(std::isfinite(l));
    for (int mdl = 0; mdl < 2; ++mdl) {
      EXPECT_GT(lam[(mdl * 2 + 0) * 3 + 0], lam[(mdl * 2 + 1) * 3 + 0])
          << "sigma_xx, model " << mdl;
    }
  }
  {
    SCOPED_TRACE("byte-identical on 1 and 2 threads");
    // The upstream chain's thread independence is tested with the DEM
    // stages; here stress (which continues the DEM) and fit are recomputed
    // on 2 threads from the same upstream artifacts.
    fs::copy(a.path, b.path, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    fs::remove_all(b.path / "stress");
    fs::remove_all(b.path / "fit");
    auto g2 = pipeline::TaskGraph::build(ci_config(), {"stress_fields"});
    auto s2 = run_graph_in(g2, b.path, 2);
    ASSERT_TRUE(s2.ok());
    EXPECT_EQ(s2.outcomes[task_of(g2, "stress")->index].kind,
              pipeline::TaskOutcome::Kind::Computed);
    for (const char* st : {"stress", "fit"}) {
      const pipeline::Task* t = task_of(graph, st);
      EXPECT_EQ(slurp(a.path / st / (t->key + ".h5")), slurp(b.path / st / (t->key + ".h5"))) << st;
    }
  }
  {
    SCOPED_TRACE("a numerically singular fit is refused");
    // The paper's geometries are well conditioned (scaled cond2 < 1e3 for
    // Delta >= 10.1 d), so the refusal is exercised with a bound below
    // Delta = 20 d's scaled cond2 (~39), on the cached stress artifact.
    io::Config cfg = ci_config().with({{"fit.max_cond", 10.0}}, "test");
    auto g = pipeline::TaskGraph::build(cfg, {"stress_fields"});
    auto s = run_graph_in(g, a.path, 1);
    EXPECT_FALSE(s.ok());
    const pipeline::Task* fit = task_of(g, "fit");
    ASSERT_TRUE(fit);
    EXPECT_EQ(s.outcomes[fit->index].kind, pipeline::TaskOutcome::Kind::Failed);
    EXPECT_NE(s.outcomes[fit->index].message.find("numerically singular"), std::string::npos)
        << s.outcomes[fit->index].message;
    EXPECT_EQ(pipeline::ArtifactStore(a.path).check("fit", fit->key),
              pipeline::ArtifactState::Missing);
    EXPECT_EQ(s.outcomes[task_of(g, "stress")->index].kind, pipeline::TaskOutcome::Kind::Cached);
  }
}

// Two disks of diameter d pressed together by an overlap delta: the DEM
// contact force is k_n delta (at rest, no dashpot), and at the contact point
// (the bond midpoint) the coarse-grained stress is, by hand,
//   sigma_xx = f L int_0^1 phi(q + s r) ds,   q = -r/2, phi = exp(-r^2/w^2)/(pi w^2)
//            = f L / (pi w^2) (1/L) int_{-L/2}^{L/2} exp(-u^2/w^2) du
//            = f erf(L / (2 w)) / (sqrt(pi) w),
// sigma_yy = sigma_xy = 0 (central force along x).
TEST(StressFit, OneStaticContactMatchesTheHandCalculation) {
  dem::Scene scene;
  scene.lx = 40.0;
  scene.ly = 40.0;
  scene.walls = false;
  scene.n_intruders = 0;
  scene.n_small = 2;
  scene.n_large = 0;
  const double delta = 0.02, L = 1.0 - delta;
  dem::State st = dem::make_state(scene, {{-0.5 * L, 3.0, false}, {0.5 * L, 3.0, false}});
  dem::DynamicsParams p;
  p.gravity = 0.0;
  dem::Simulation sim(scene, p, st);
  const auto cs = sim.contacts();
  ASSERT_EQ(cs.size(), 1u);
  const dem::ContactRecord& c = cs[0];
  EXPECT_NEAR(std::fabs(c.fx), delta, 1e-12);  // k_n = 1
  EXPECT_NEAR(c.fn, delta, 1e-12);             // repulsive
  EXPECT_NEAR(std::fabs(c.branch_x), L, 1e-12);

  analysis::CoarseGrainParams cp;  // w = 2, cut-off 4 w
  cp.Lx = scene.lx;
  cp.subtract_mean_velocity = true;
  analysis::CoarseGrainer cg({{0.0, 3.0}, {0.0, 5.0}}, cp);
  const auto S = sim.state();
  std::vector<analysis::Contact> con = {{static_cast<std::size_t>(c.i),
                                         static_cast<std::size_t>(c.j), c.branch_x, c.branch_y,
                                         c.fx, c.fy}};
  cg.add_frame({S.x, S.y, S.vx, S.vy, S.mass}, con);
  const auto field = cg.mean();
  const double w = 2.0;
  const double hand = delta * std::erf(L / (2.0 * w)) / (std::sqrt(std::numbers::pi) * w);
  EXPECT_NEAR(field.total(0).xx, hand, 1e-14);
  EXPECT_GT(field.total(0).xx, 0.0);  // compression positive
  EXPECT_NEAR(field.total(0).yy, 0.0, 1e-18);
  EXPECT_NEAR(field.total(0).xy, 0.0, 1e-18);
  // 2 d above the contact: the same line integral times exp(-4/w^2).
  EXPECT_NEAR(field.total(1).xx, hand * std::exp(-4.0 / (w * w)), 1e-14);
}

// A disk resting on the upper intruder's top with overlap delta, under the
// stage's contact-point convention: the bond runs from the disk centre to
// the contact point only, length l = r - delta/2, so at the contact point
// (an end of the segment) sigma_yy = f l (1/(pi w^2)) (1/l) int_0^l
// exp(-u^2/w^2) du = f erf(l/w) / (2 sqrt(pi) w); inside the intruder at its
// centre the field is only the kernel tail.
TEST(StressFit, AnIntruderContactIsIntegratedToTheContactPoint) {
  dem::Scene scene;
  scene.lx = 40.0;
  scene.ly = 60.0;
  scene.walls = false;
  scene.n_intruders = 2;
  scene.n_small = 1;
  scene.n_large = 0;
  const double delta = 0.01, r = 0.5;
  const double yc = 10.0 + 5.0 + r - delta;  // upper intruder at y = 10, radius 5
  dem::State st = dem::make_state(scene, {{0.0, yc, false}});
  dem::DynamicsParams p;
  p.gravity = 0.0;
  dem::Simulation sim(scene, p, st);
  const auto cs = sim.contacts();
  ASSERT_EQ(cs.size(), 1u);
  const dem::ContactRecord& c = cs[0];
  const auto S = sim.state();
  ASSERT_EQ(S.kind[c.i], 2);         // the intruder is i
  EXPECT_NEAR(c.fy, -delta, 1e-12);  // the disk pushes the intruder down
  // The stage's conversion (pipeline/dem_bridge.h): segment r_j -> c,
  // listed from the disk with the force on the disk; the intruder's part of
  // the branch, (r_I - c) f, goes to the interior sum.
  const double Lb = std::hypot(c.branch_x, c.branch_y);
  const double l = r - 0.5 * delta;  // by hand: disk centre to contact point
  std::array<double, 4> interior = {0.0, 0.0, 0.0, 0.0};
  const std::vector<analysis::Contact> con =
      pipeline::coarse_grain_contacts(S, cs, true, &interior);
  ASSERT_EQ(con.size(), 1u);
  EXPECT_EQ(con[0].i, static_cast<std::size_t>(c.j));
  EXPECT_NEAR(con[0].ry, l, 1e-12);  // r_j - c points up, from the contact to the disk centre
  EXPECT_NEAR(con[0].rx, 0.0, 1e-15);
  EXPECT_NEAR(con[0].fy, delta, 1e-12);  // the force on the disk, up
  // Interior: (r_I - c)_y f_y with r_I - c = -(5 - delta/2) e_y, f_y = -delta.
  EXPECT_NEAR(interior[3], (5.0 - 0.5 * delta) * delta, 1e-12);
  EXPECT_NEAR(interior[3] + con[0].ry * con[0].fy, Lb * delta, 1e-12);  // the whole branch
  // Without the cut, the whole branch with the force on the intruder.
  const auto whole = pipeline::coarse_grain_contacts(S, cs, false);
  EXPECT_EQ(whole[0].i, static_cast<std::size_t>(c.i));
  EXPECT_NEAR(whole[0].ry, -Lb, 1e-12);
  analysis::CoarseGrainParams cp;
  cp.Lx = scene.lx;
  const double ycontact = yc - l;
  analysis::CoarseGrainer cg({{0.0, ycontact}, {0.0, 10.0}}, cp);
  cg.add_frame({S.x, S.y, S.vx, S.vy, S.mass}, con);
  const auto field = cg.mean();
  const double w = 2.0;
  const double hand = delta * std::erf(l / w) / (2.0 * std::sqrt(std::numbers::pi) * w);
  EXPECT_NEAR(field.total(0).yy, hand, 1e-14);
  EXPECT_NEAR(field.total(0).xx, 0.0, 1e-18);
  // At the intruder centre, 5 d from the segment: the kernel tail only,
  // below exp(-(5 - delta/2)^2 / w^2) / (pi w^2) * f l.
  EXPECT_LT(field.total(1).yy,
            delta * l * std::exp(-std::pow(5.0 - delta, 2) / (w * w)) / (std::numbers::pi * w * w));
  // The Eq. (6) branch term f L would put much more there.
  EXPECT_GT(delta * Lb * 0.1 / (std::numbers::pi * w * w), 100.0 * field.total(1).yy);
}

// An intruder loaded by known contact forces, through the stage's own
// functions (the bridge's surface contacts, the tractions on refined nodes,
// their order-8 series): the series give back the applied force, the
// contact points lie on the surface, and the lower intruder's mirrored
// series give back its force with y flipped.
TEST(StressFit, KnownContactForcesOnAnIntruderComeBackFromItsSurfaceSeries) {
  const analysis::Bipolar geo(20.0, 10.0);
  const int K = 64;
  const int M = analysis::traction_refinement(geo, K, 1.0);
  const analysis::SurfaceNodes fine = analysis::surface_nodes(geo, K * M);
  // A state with disks around both intruders (ids 0..n-3 disks, then the
  // lower and the upper intruder).
  dem::State st;
  const int n_disks = 24;
  for (int i = 0; i < n_disks + 2; ++i) {
    const bool intruder = i >= n_disks;
    st.x.push_back(0.0);
    st.y.push_back(0.0);
    st.radius.push_back(intruder ? 5.0 : 0.5);
    st.kind.push_back(
        static_cast<std::int32_t>(intruder ? dem::Kind::Intruder : dem::Kind::Mobile));
  }
  std::vector<dem::ContactRecord> records;
  double fx[2] = {0, 0}, fy[2] = {0, 0};
  for (int q = 0; q < n_disks; ++q) {
    const int k = q % 2;  // 0 lower, 1 upper
    const double phi = 2.0 * std::numbers::pi * (q + 0.3) / n_disks, overlap = 1e-3 * (1 + q % 3);
    const double L = 5.5 - overlap;  // centre distance
    dem::ContactRecord c;
    c.i = n_disks + k;
    c.j = q;
    c.branch_x = -L * std::cos(phi);  // r_i - r_j: the disk sits at phi from the intruder
    c.branch_y = -L * std::sin(phi);
    c.overlap = overlap;
    const double fn = 1e-3 * (1.0 + std::max(0.0, std::cos(phi))), ft = 2e-4 * std::sin(3 * phi);
    c.fx = -fn * std::cos(phi) - ft * std::sin(phi);  // pushes the intruder inward, plus friction
    c.fy = -fn * std::sin(phi) + ft * std::cos(phi);
    fx[k] += c.fx;
    fy[k] += c.fy;
    records.push_back(c);
  }
  const auto on = pipeline::intruder_surface_contacts(st, records, 2);
  ASSERT_EQ(on.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(on[k].size(), static_cast<std::size_t>(n_disks / 2));
    for (const auto& c : on[k]) EXPECT_NEAR(std::hypot(c.x, c.y), 5.0, 2e-3);
    const auto contacts = k == 1 ? on[k] : analysis::mirror_to_upper(on[k]);
    const analysis::SurfaceStress s =
        analysis::surface_stress(fine, analysis::surface_traction(fine, contacts, 1.0));
    const analysis::FourierSeries rr = analysis::fourier_dft_uniform(s.rr, 8, fine.theta0());
    const analysis::FourierSeries rt = analysis::fourier_dft_uniform(s.rt, 8, fine.theta0());
    const analysis::PlaneForce F = analysis::fourier_surface_force(fine, rr, rt);
    const double mag = std::hypot(fx[k], fy[k]);
    EXPECT_NEAR(F.x, fx[k], 0.01 * mag) << "intruder " << k;
    EXPECT_NEAR(k == 1 ? F.y : -F.y, fy[k], 0.01 * mag) << "intruder " << k;
  }
}

// The stuck check fails a creeping scene: above yield the pair never holds
// still, so the stress stage fails with its diagnostic and writes nothing.
TEST(StressFit, ACreepingSceneIsRefused) {
  TempDir dir;
  io::Config cfg = ci_config().with({{"drag.force", 0.05},
                                     {"stress.seeds", std::int64_t{1}},
                                     {"stress.frames", std::int64_t{2}},
                                     {"stress.frame_interval", 5.0},
                                     {"stress.settle_max_time", 100.0}},
                                    "test");
  auto g = pipeline::TaskGraph::build(cfg, {"stress"});
  auto s = run_graph_in(g, dir.path, 1);
  EXPECT_FALSE(s.ok());
  const pipeline::Task* t = task_of(g, "stress");
  ASSERT_TRUE(t);
  EXPECT_EQ(s.outcomes[t->index].kind, pipeline::TaskOutcome::Kind::Failed);
  EXPECT_NE(s.outcomes[t->index].message.find("no seed came to rest"), std::string::npos)
      << s.outcomes[t->index].message;
  EXPECT_EQ(pipeline::ArtifactStore(dir.path).check("stress", t->key),
            pipeline::ArtifactState::Missing);
}

// With the whole branch integrated to the intruder centre there is no
// interior part: the domain integral of the field alone is the Eq. (6)
// box average, an independent check of the kernel's bond integral and of
// the grid's coverage.
TEST(StressFit, WithCentreBondsTheDomainIntegralAloneIsTheEq6Average) {
  TempDir dir;
  io::Config cfg = ci_config().with({{"stress.intruder_bond", std::string("centre")}}, "test");
  auto g = pipeline::TaskGraph::build(cfg, {"stress_fields"});
  ASSERT_TRUE(run_graph_in(g, dir.path, 1).ok());
  auto stress = pipeline::ArtifactStore(dir.path).load("stress", task_of(g, "stress")->key);
  ASSERT_TRUE(stress);
  for (double v : stress->f64("check/intruder_interior")) EXPECT_EQ(v, 0.0);
  for (double r : stress->f64("check/rel_error_contact")) EXPECT_LT(r, 1e-6);
  const auto& eq6 = stress->f64("check/eq6_contact");
  const auto& integ = stress->f64("check/domain_integral_contact");
  for (std::size_t q = 0; q < eq6.size(); ++q)
    EXPECT_NEAR(integ[q], eq6[q], 1e-6 * (std::fabs(eq6[0]) + std::fabs(eq6[3])));
}
