// The DEM stages through the pipeline: the paper scene packs to phi = 0.80
// with overlaps <= 1e-3 d, equilibrates to rest, and its artifacts are
// byte-identical for 1 and 2 threads.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include "pipeline/dem_bridge.h"
#include "pipeline/runner.h"
#include "test_support.h"

using namespace granudrag;
using granudrag::testing::TempDir;
namespace fs = std::filesystem;

namespace {

using granudrag::testing::ci_config;
using granudrag::testing::slurp;

pipeline::RunSummary run_to(const std::string&, const fs::path& cache, int threads,
                            pipeline::TaskGraph& g) {
  return granudrag::testing::run_quietly(g, cache, 1, {}, threads);
}

}  // namespace

TEST(DemStages, PaperScenePacksEquilibratesAndIsThreadIndependent) {
  TempDir a, b;
  io::Config cfg = ci_config();
  auto g1 = pipeline::TaskGraph::build(cfg, {"equilibrate"});
  auto g2 = pipeline::TaskGraph::build(cfg, {"equilibrate"});
  ASSERT_TRUE(run_to("equilibrate", a.path, 1, g1).ok());
  ASSERT_TRUE(run_to("equilibrate", b.path, 2, g2).ok());

  pipeline::ArtifactStore store(a.path);
  const pipeline::Task* pack = g1.find_by_label("pack");
  const pipeline::Task* eq = g1.find_by_label("equilibrate");
  ASSERT_TRUE(pack && eq);
  auto packed = store.load("pack", pack->key);
  ASSERT_TRUE(packed);
  EXPECT_NEAR(packed->scalar("phi"), 0.80, 1e-9);
  EXPECT_LE(packed->scalar("max_overlap"), 1e-3);
  dem::State s = pipeline::get_state(*packed, "state");
  EXPECT_EQ(s.size(), 3876u + 124u + 2u);

  auto relaxed = store.load("equilibrate", eq->key);
  ASSERT_TRUE(relaxed);
  dem::State r = pipeline::get_state(*relaxed, "state");
  // Intruders (ids last) at rest at the end of equilibration.
  for (std::size_t k = r.size() - 2; k < r.size(); ++k) EXPECT_EQ(r.vx[k], 0.0);
  EXPECT_LE(relaxed->f64("ke_per_body").back(), cfg.real("equilibrate.ke_threshold"));

  // Same inputs, 1 or 2 threads: byte-identical artifacts.
  for (const auto* t : {pack, eq}) {
    fs::path pa = a.path / t->stage->name() / (t->key + ".h5");
    fs::path pb = b.path / t->stage->name() / (t->key + ".h5");
    EXPECT_EQ(slurp(pa), slurp(pb)) << t->label;
  }
}

TEST(DemStages, StateSurvivesTheArtifactRoundTrip) {
  TempDir a;
  io::Config cfg = ci_config();
  auto g = pipeline::TaskGraph::build(cfg, {"pack"});
  ASSERT_TRUE(run_to("pack", a.path, 1, g).ok());
  pipeline::ArtifactStore store(a.path);
  auto packed = store.load("pack", g.find_by_label("pack")->key);
  ASSERT_TRUE(packed);
  dem::State s = pipeline::get_state(*packed, "state");
  io::ArtifactData again;
  pipeline::put_state(again, "state", s);
  EXPECT_TRUE(pipeline::get_state(again, "state") == s);
  EXPECT_EQ(dem::hash_state(pipeline::get_state(again, "state")), dem::hash_state(s));
}

TEST(DemStages, AnUnstableTimeStepIsRefusedBeforeAnythingRuns) {
  io::Config cfg = ci_config().with({{"integration.dt", 2.0}}, "test");
  try {
    pipeline::TaskGraph::build(cfg, {"equilibrate"});
    FAIL() << "an unstable dt was accepted";
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test: integration.dt = 2.0: time step dt = 2 t0 is "
                                         "beyond the stability bound"),
              std::string::npos)
        << e.what();
  }
  // The stage refuses it too, should it ever be handed one.
  TempDir a;
  io::Config ok = ci_config();
  auto g = pipeline::TaskGraph::build(ok, {"pack"});
  ASSERT_TRUE(run_to("pack", a.path, 1, g).ok());
  pipeline::ArtifactStore store(a.path);
  const pipeline::Task* size = g.find_by_label("size");
  const pipeline::Task* pack = g.find_by_label("pack");
  auto size_data = store.load("size", size->key);
  auto pack_data = store.load("pack", pack->key);
  ASSERT_TRUE(size_data && pack_data);
  struct Quiet final : pipeline::TaskProgress {
    void update(double, double, const std::string&) override {}
    void note(const std::string&) override {}
  } progress;
  pipeline::StageContext ctx(*pipeline::find_stage("equilibrate"), cfg,
                             {{"size", &*size_data}, {"pack", &*pack_data}}, progress, 1);
  EXPECT_THROW(pipeline::find_stage("equilibrate")->run(ctx), std::invalid_argument);
}

TEST(DemStages, IntruderDensitySetsTheIntruderMass) {
  TempDir a;
  io::Config cfg = ci_config().with({{"scene.intruder_density", 2.0}}, "test");
  auto g = pipeline::TaskGraph::build(cfg, {"pack"});
  ASSERT_TRUE(run_to("pack", a.path, 1, g).ok());
  pipeline::ArtifactStore store(a.path);
  auto packed = store.load("pack", g.find_by_label("pack")->key);
  ASSERT_TRUE(packed);
  dem::State s = pipeline::get_state(*packed, "state");
  // (D/d)^2 m = 100 m at density 1; the last two particles are the intruders.
  EXPECT_DOUBLE_EQ(s.mass[s.size() - 1], 200.0);
  EXPECT_DOUBLE_EQ(s.mass[s.size() - 2], 200.0);
  for (std::size_t i = 0; i < 3876; ++i)  // mobile disks: m or 1.96 m, untouched
    EXPECT_TRUE(s.mass[i] == 1.0 || s.mass[i] == 1.4 * 1.4) << i;
}
