// Extreme cases through the real stages (docs/stability.md): the paper box of
// the ci profile with one parameter pushed to an end of its range. Each case
// must end in a correct result or a clear error, and no drag artifact may
// hold a NaN (the simulation's watchdog refuses to write one).
//   - mu_b = 0: no yield force, the pair moves under a force a fifth of F_Y;
//     mu_b = 1: F_Y ~ 5 times larger, the pair is stuck at 2.5 F_Y(0.2);
//   - mu = 0 and mu = 1: the bed flows and stays finite; frictionless grains
//     let the pair go faster;
//   - D = 20 d and 40 d (mass ratio 400 and 1600): the size stage, packing,
//     equilibration and a drag run;
//   - phi = 0.60 and 0.84 pack within the overlap bound; 0.86 is refused as
//     jammed and writes no artifact.
// Runs are short (a few hundred t0), a few seconds each.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "pipeline/runner.h"
#include "test_support.h"

using namespace granudrag;
using granudrag::testing::ci_config;
using granudrag::testing::TempDir;

namespace {

struct Outcome {
  bool ok = false;
  std::string failure;                               // the error of the failed task
  std::map<std::string, io::ArtifactData> by_stage;  // the last task of each stage
};

Outcome run(const io::Config& cfg, const std::string& target, const std::filesystem::path& cache) {
  auto g = pipeline::TaskGraph::build(cfg, {target});
  pipeline::ArtifactStore store(cache);
  std::ostringstream log;
  pipeline::ProgressBoard board(log, false);
  pipeline::RunOptions opt;
  opt.threads = 1;
  Outcome out;
  const pipeline::RunSummary s = pipeline::run_graph(g, store, opt, board);
  out.ok = s.ok();
  for (const auto& o : s.outcomes)
    if (o.kind == pipeline::TaskOutcome::Kind::Failed) out.failure += o.message + "\n";
  for (const auto& t : g.tasks())
    if (auto a = store.load(t->stage->name(), t->key)) out.by_stage[t->stage->name()] = *a;
  return out;
}

void expect_all_finite(const io::ArtifactData& a, const std::string& what) {
  for (const auto& [name, d] : a.datasets())
    if (d.kind == io::Dataset::Kind::Float64)
      for (double v : d.f64)
        if (!std::isfinite(v)) {
          ADD_FAILURE() << what << ": " << name << " holds " << v;
          return;
        }
}

io::Config short_drag(std::map<std::string, io::Value> extra, double force, double time = 600.0) {
  extra["drag.force"] = force;
  extra["drag.max_time"] = time;
  extra["drag.min_time"] = time;
  return ci_config().with(extra, "test");
}

TEST(StabilityCases, NoBottomFrictionNoYield) {
  TempDir cache;
  // F = 0.004 per intruder is a fifth of F_Y at mu_b = 0.2 (a pair there stays put).
  Outcome o = run(short_drag({{"bottom.mu_b", 0.0}}, 0.004), "steady", cache.path);
  ASSERT_TRUE(o.ok) << o.failure;
  const auto& st = o.by_stage.at("steady");
  EXPECT_NE(st.attribute("state"), "stuck") << st.attribute("reason");
  EXPECT_GT(st.scalar("displacement"), 1.0);
  expect_all_finite(o.by_stage.at("drag"), "drag mu_b = 0");
  std::printf("mu_b = 0, F = 0.004: %s, displacement %.2f d in %.0f t0\n",
              st.attribute("state").c_str(), st.scalar("displacement"), st.scalar("duration"));
}

TEST(StabilityCases, StrongBottomFrictionHolds) {
  TempDir cache;
  Outcome o = run(short_drag({{"bottom.mu_b", 1.0}}, 0.05, 1500.0), "steady", cache.path);
  ASSERT_TRUE(o.ok) << o.failure;
  const auto& st = o.by_stage.at("steady");
  EXPECT_EQ(st.attribute("state"), "stuck");
  expect_all_finite(o.by_stage.at("drag"), "drag mu_b = 1");
  std::printf("mu_b = 1, F = 0.05: %s, displacement %.2f d, stopped after %.0f t0\n",
              st.attribute("state").c_str(), st.scalar("displacement"), st.scalar("duration"));
}

TEST(StabilityCases, ContactFrictionExtremes) {
  TempDir cache;
  double V[2];
  const double mus[2] = {0.0, 1.0};
  for (int k = 0; k < 2; ++k) {
    Outcome o = run(short_drag({{"contact.mu", mus[k]}}, 0.05, 400.0), "steady", cache.path);
    ASSERT_TRUE(o.ok) << "mu = " << mus[k] << ": " << o.failure;
    expect_all_finite(o.by_stage.at("drag"), "drag mu = " + std::to_string(mus[k]));
    V[k] = o.by_stage.at("steady").scalar("displacement");
  }
  EXPECT_GT(V[0], V[1]) << "frictionless grains should let the pair travel further";
  std::printf("F = 0.05, 400 t0: displacement %.2f d at mu = 0, %.2f d at mu = 1\n", V[0], V[1]);
}

TEST(StabilityCases, LargeIntruders) {
  TempDir cache;
  for (double D : {20.0, 40.0}) {
    Outcome o = run(short_drag({{"scene.D", D}, {"scene.Delta", 1.25 * D}}, 0.05, 200.0), "steady",
                    cache.path);
    ASSERT_TRUE(o.ok) << "D = " << D << ": " << o.failure;
    expect_all_finite(o.by_stage.at("drag"), "drag D = " + std::to_string(D));
    const auto& size = o.by_stage.at("size");
    EXPECT_GT(size.scalar("Ly"), 1.25 * D + D) << "both intruders fit between the walls";
    const auto& st = o.by_stage.at("steady");
    std::printf("D = %.0f d: Lx = %.0f, Ly = %.2f, %s, displacement %.2f d in 200 t0\n", D,
                size.scalar("Lx"), size.scalar("Ly"), st.attribute("state").c_str(),
                st.scalar("displacement"));
  }
}

TEST(StabilityCases, PackingFractionRange) {
  TempDir cache;
  for (double phi : {0.60, 0.84}) {
    Outcome o = run(ci_config().with({{"scene.phi", phi}}, "test"), "equilibrate", cache.path);
    ASSERT_TRUE(o.ok) << "phi = " << phi << ": " << o.failure;
    const auto& pack = o.by_stage.at("pack");
    EXPECT_NEAR(pack.scalar("phi"), phi, 1e-3);
    EXPECT_LE(pack.scalar("max_overlap"), 1e-3);
  }
  // Above the packer's limit (phi_J ~ 0.842) but below what the keys alone
  // refuse (0.845): only packing finds it, and writes nothing.
  Outcome o = run(ci_config().with({{"scene.phi", 0.845}}, "test"), "equilibrate", cache.path);
  EXPECT_FALSE(o.ok);
  EXPECT_NE(o.failure.find("jammed at phi = 0.845"), std::string::npos) << o.failure;
  EXPECT_EQ(o.by_stage.count("pack"), 0u) << "a failed packing wrote an artifact";
  // Beyond it: refused before anything runs.
  EXPECT_THROW(
      pipeline::TaskGraph::build(ci_config().with({{"scene.phi", 0.86}}, "test"), {"equilibrate"}),
      io::ConfigError);
}

}  // namespace
