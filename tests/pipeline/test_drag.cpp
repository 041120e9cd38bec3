// Real drag runs in the ci profile (paper box, rotating disks): a pair pulled
// well above the yield force moves at a resolved speed, one pulled well below
// it arrests, and the yield search of the ci profile brackets F_Y between the
// two. Each drag run takes a few seconds of one core; the search under a
// minute.
#include <gtest/gtest.h>

#include <sstream>

#include "pipeline/runner.h"
#include "test_support.h"

using namespace granudrag;
using granudrag::testing::TempDir;

namespace {

io::Config ci_config() {
  return io::load_config(std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml",
                         model::paper_schema());
}

// Runs `targets` of `cfg` into `cache` and returns the artifact of the task labelled `label`.
std::optional<io::ArtifactData> run_and_load(const io::Config& cfg,
                                             const std::vector<std::string>& targets,
                                             const std::filesystem::path& cache,
                                             const std::string& stage) {
  auto g = pipeline::TaskGraph::build(cfg, targets);
  pipeline::ArtifactStore store(cache);
  std::ostringstream log;
  pipeline::ProgressBoard board(log, false);
  pipeline::RunOptions opt;
  opt.threads = 1;
  if (!pipeline::run_graph(g, store, opt, board).ok()) return std::nullopt;
  for (const auto& t : g.tasks())
    if (t->stage->name() == stage) return store.load(stage, t->key);
  return std::nullopt;
}

}  // namespace

// F = 0.05 k_n d per intruder is ~2.5 F_Y (F_Y ~ 0.02 with rotation): the
// pair moves. Over its first 1000 t0 it averages 0.018-0.024 d/t0 (long runs
// settle at 0.058 after 2e4 t0, docs/steady-state.md, so V here is a
// transient speed); 0.015 < V < 0.03 holds that band with a margin and fails
// a factor-2 change of the drag.
TEST(DragRun, AboveYieldThePairMoves) {
  TempDir cache;
  io::Config cfg = ci_config().with({{"drag.force", 0.05}, {"drag.max_time", 1000.0}}, "test");
  auto steady = run_and_load(cfg, {"steady"}, cache.path, "steady");
  ASSERT_TRUE(steady);
  EXPECT_EQ(steady->attribute("state"), "moving") << steady->attribute("state_reason");
  EXPECT_NE(steady->attribute("stop_reason"), "stuck");
  const double V = steady->scalar("V");
  EXPECT_GT(V, 0.015);
  EXPECT_LT(V, 0.03);
  EXPECT_GT(steady->scalar("V_ci_lo"), 0.0);
  EXPECT_GT(steady->scalar("displacement"), 5.0);
  EXPECT_TRUE(std::isfinite(steady->scalar("geweke_z")));
  // The flag is consistent with its parts.
  const bool flagged = steady->i64("steady").at(0) == 1;
  EXPECT_EQ(flagged, steady->attribute("quality") == "steady");
  if (flagged) {
    EXPECT_EQ(steady->attribute("stop_reason"), "converged");
    EXPECT_LT(std::abs(steady->scalar("geweke_z")), 1.96);
  }
}

// F = 0.01 is half of F_Y: the pair stops dead within a few d and the stop
// rule ends the run stuck after stuck_window (500 t0) at rest.
TEST(DragRun, BelowYieldThePairIsStuck) {
  TempDir cache;
  io::Config cfg = ci_config().with({{"drag.force", 0.01}, {"drag.max_time", 1500.0}}, "test");
  auto steady = run_and_load(cfg, {"steady"}, cache.path, "steady");
  ASSERT_TRUE(steady);
  EXPECT_EQ(steady->attribute("state"), "stuck");
  EXPECT_EQ(steady->attribute("stop_reason"), "stuck");
  EXPECT_EQ(steady->attribute("quality"), "stuck");
  EXPECT_EQ(steady->i64("steady").at(0), 0);
  EXPECT_LT(std::abs(steady->scalar("V_tail")), 2e-5);  // < 0.01 d per 500 t0
  EXPECT_LT(steady->scalar("duration"), 1500.0);        // ended by the stop rule
}

// The ci profile's fig4 search at mu_b = 0.2 (Delta = 15d): Done with a
// bracket of width <= 50% of F_lo ([0.018, 0.027] today), which must hold the
// full profile's F_Y over four packings (0.0186-0.0208, brackets of 3%) and
// stay below 0.03: without disk rotation F_Y is 0.039, and a factor 2 either
// way leaves [0.015, 0.03].
TEST(DragRun, CiYieldSearchBracketsTheYieldForce) {
  TempDir cache;
  auto y = run_and_load(ci_config(), {"fig4_yield"}, cache.path, "yield");
  ASSERT_TRUE(y);
  EXPECT_EQ(y->attribute("status"), "done");
  const double lo = y->scalar("F_lo"), hi = y->scalar("F_hi");
  EXPECT_LT(lo, hi);
  EXPECT_LE(hi - lo, 0.5 * lo * (1 + 1e-12));
  EXPECT_GE(lo, 0.015);
  EXPECT_LE(hi, 0.03);
  EXPECT_LE(lo, 0.0185);  // below every packing's stuck end (0.01856 the lowest) ...
  EXPECT_GE(hi, 0.0209);  // ... and above every moving end (0.02081 the highest)
  EXPECT_NEAR(y->scalar("F_Y_over_mu_b_m_g"), y->scalar("F_Y") / (0.2 * 1e-4), 1e-6);
}

// Extend, don't restart: a run asked for with a larger drag.max_time (and a
// larger drag.min_time) continues the cached shorter run that ended on its
// max_time, and writes bit for bit the artifact of a run made in one go;
// the provenance names the run it continued. The target error is out of
// reach, so neither run stops early; the short run's max_time (1050 t0) is
// not a multiple of the 100 t0 check interval, so the continued run must
// first step to the next check.
TEST(DragRun, ExtendingARunEqualsRunningItInOneGo) {
  auto bytes = [&](const std::filesystem::path& p) { return granudrag::testing::slurp(p); };
  io::Config base = ci_config().with(
      {{"drag.force", 0.05}, {"drag.target_rel_error", 1e-6}, {"drag.min_time", 300.0}}, "test");
  const io::Config shorter = base.with({{"drag.max_time", 1050.0}}, "test");
  const io::Config longer =
      base.with({{"drag.max_time", 1600.0}, {"drag.min_time", 400.0}}, "test");
  TempDir one_go, extended;
  // One go.
  auto a = run_and_load(longer, {"drag"}, one_go.path, "drag");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->attribute("stop_reason"), "max_time");
  // Short, then long.
  auto s = run_and_load(shorter, {"drag"}, extended.path, "drag");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->attribute("stop_reason"), "max_time");
  auto b = run_and_load(longer, {"drag"}, extended.path, "drag");
  ASSERT_TRUE(b);
  auto g = pipeline::TaskGraph::build(longer, {"drag"});
  const pipeline::Task* drag = nullptr;
  for (const auto& t : g.tasks())
    if (t->stage->name() == "drag") drag = t.get();
  ASSERT_TRUE(drag);
  auto gs = pipeline::TaskGraph::build(shorter, {"drag"});
  std::string short_key;
  for (const auto& t : gs.tasks())
    if (t->stage->name() == "drag") short_key = t->key;
  const auto prov = pipeline::ArtifactStore(extended.path).provenance("drag", drag->key);
  ASSERT_TRUE(prov);
  EXPECT_EQ(prov->extended_from, short_key);
  EXPECT_EQ(pipeline::ArtifactStore(one_go.path).provenance("drag", drag->key)->extended_from, "");
  EXPECT_EQ(a->f64("time").size(), b->f64("time").size());
  EXPECT_EQ(a->f64("intruder_x"), b->f64("intruder_x"));
  EXPECT_EQ(a->f64("intruder_fx"), b->f64("intruder_fx"));
  EXPECT_EQ(a->f64("final_state/x"), b->f64("final_state/x"));
  const auto path = pipeline::ArtifactStore(one_go.path).path_for("drag", drag->key);
  EXPECT_EQ(bytes(path), bytes(pipeline::ArtifactStore(extended.path).path_for("drag", drag->key)));
}
