// The task runner: skipping, dependency order, parallelism, --force,
// failures, and the reasons `status` gives.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "pipeline/runner.h"
#include "test_support.h"

using namespace granudrag;
using granudrag::testing::CountingStage;
using granudrag::testing::TempDir;
namespace fs = std::filesystem;

namespace {

struct Chain {
  // parent reads scene.phi; child reads bottom.mu_b and the parent; other
  // reads contact.mu only.
  CountingStage parent{"parent", {}, {"scene.phi"}};
  CountingStage child{"child", {"parent"}, {"bottom.mu_b"}};
  CountingStage other{"other", {}, {"contact.mu"}};
  pipeline::StageResolver resolver() {
    return [this](const std::string& n) -> const pipeline::Stage* {
      if (n == "parent") return &parent;
      if (n == "child") return &child;
      if (n == "other") return &other;
      return nullptr;
    };
  }
  pipeline::TaskGraph graph(const io::Config& c) {
    pipeline::TaskGraph g(resolver());
    g.add(child, c);
    g.add(other, c);
    return g;
  }
};

pipeline::RunSummary run(pipeline::TaskGraph& g, const fs::path& cache, int jobs = 1,
                         std::set<std::string> force = {}) {
  return granudrag::testing::run_quietly(g, cache, jobs, std::move(force));
}

io::Config config_with(std::map<std::string, io::Value> o) {
  return io::Config(model::paper_schema()).with(o, "test");
}

}  // namespace

TEST(Runner, ComputesInDependencyOrderThenSkipsEverything) {
  TempDir dir;
  Chain ch;
  auto g = ch.graph(io::Config(model::paper_schema()));
  ASSERT_EQ(g.tasks().size(), 3u);
  EXPECT_EQ(g.tasks()[0]->label, "parent");  // upstream first
  auto s = run(g, dir.path, 2);
  EXPECT_EQ(s.computed, 3);
  pipeline::ArtifactStore store(dir.path);
  auto child = store.load("child", g.tasks()[1]->key);
  ASSERT_TRUE(child);
  EXPECT_DOUBLE_EQ(child->scalar("value"), 0.8 + 0.2);  // mu_b + parent's phi
  auto again = run(g, dir.path, 2);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.cached, 3);
  EXPECT_EQ(ch.parent.runs + ch.child.runs + ch.other.runs, 3);
}

TEST(Runner, IndependentTasksRunInParallel) {
  TempDir dir;
  CountingStage a("a", {}, {"scene.phi"}), b("b", {}, {"contact.mu"});
  a.sleep_ms = b.sleep_ms = 400;
  pipeline::TaskGraph g([](const std::string&) { return nullptr; });
  io::Config c(model::paper_schema());
  g.add(a, c);
  g.add(b, c);
  auto t0 = std::chrono::steady_clock::now();
  run(g, dir.path, 2);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(seconds, 0.75);  // serial would take at least 0.8 s
}

TEST(Runner, ChangingAKeyRerunsOnlyTheStagesThatReadIt) {
  TempDir dir;
  Chain ch;
  auto g = ch.graph(io::Config(model::paper_schema()));
  run(g, dir.path);
  // contact.mu is read by `other` only.
  auto g2 = ch.graph(config_with({{"contact.mu", 0.3}}));
  auto s = run(g2, dir.path);
  EXPECT_EQ(s.computed, 1);
  EXPECT_EQ(ch.other.runs, 2);
  EXPECT_EQ(ch.parent.runs, 1);
  // scene.phi is read by `parent`, so its child reruns too (upstream key changed).
  auto g3 = ch.graph(config_with({{"contact.mu", 0.3}, {"scene.phi", 0.82}}));
  s = run(g3, dir.path);
  EXPECT_EQ(s.computed, 2);
  EXPECT_EQ(ch.parent.runs, 2);
  EXPECT_EQ(ch.child.runs, 2);
  EXPECT_EQ(ch.other.runs, 2);
}

TEST(Runner, ForceRerunsAStageAndEverythingBelowIt) {
  TempDir dir;
  Chain ch;
  auto g = ch.graph(io::Config(model::paper_schema()));
  run(g, dir.path);
  auto s = run(g, dir.path, 1, {"parent"});
  EXPECT_EQ(s.computed, 2);  // parent and child, not other
  EXPECT_EQ(s.cached, 1);
  EXPECT_EQ(ch.parent.runs, 2);
  EXPECT_EQ(ch.child.runs, 2);
  EXPECT_EQ(ch.other.runs, 1);
  s = run(g, dir.path, 1, {"child"});
  EXPECT_EQ(s.computed, 1);
  EXPECT_EQ(ch.child.runs, 3);
}

TEST(Runner, AFailedTaskWritesNothingAndItsDependentsAreSkipped) {
  TempDir dir;
  Chain ch;
  ch.parent.fail = true;
  auto g = ch.graph(io::Config(model::paper_schema()));
  auto s = run(g, dir.path, 2);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.failed, 1);
  EXPECT_EQ(s.skipped, 1);
  EXPECT_EQ(s.computed, 1);  // `other` does not depend on parent
  EXPECT_NE(s.outcomes[0].message.find("deliberate failure"), std::string::npos);
  EXPECT_EQ(ch.child.runs, 0);
  pipeline::ArtifactStore store(dir.path);
  EXPECT_EQ(store.check("parent", g.tasks()[0]->key), pipeline::ArtifactState::Missing);
  for (const auto& f : fs::recursive_directory_iterator(dir.path))
    EXPECT_EQ(f.path().string().find(".tmp."), std::string::npos);
}

TEST(Runner, StatusSaysWhichKeyOrUpstreamChanged) {
  TempDir dir;
  Chain ch;
  auto g = ch.graph(io::Config(model::paper_schema()));
  pipeline::ArtifactStore store(dir.path);
  for (const auto& st : pipeline::graph_status(g, store)) {
    EXPECT_EQ(st.state, pipeline::TaskStatus::State::Missing);
    EXPECT_EQ(st.reasons.at(0), "never computed");
  }
  run(g, dir.path);
  for (const auto& st : pipeline::graph_status(g, store))
    EXPECT_EQ(st.state, pipeline::TaskStatus::State::Cached);

  auto g2 = ch.graph(config_with({{"scene.phi", 0.82}}));
  auto st = pipeline::graph_status(g2, store);
  ASSERT_EQ(st.size(), 3u);
  EXPECT_EQ(st[0].state, pipeline::TaskStatus::State::Stale);
  ASSERT_EQ(st[0].reasons.size(), 1u);
  EXPECT_EQ(st[0].reasons[0], "key scene.phi changed 0.8 -> 0.82");
  EXPECT_EQ(st[1].state, pipeline::TaskStatus::State::Stale);
  EXPECT_EQ(st[1].reasons.at(0).rfind("upstream parent changed", 0), 0u) << st[1].reasons[0];
  EXPECT_EQ(st[2].state, pipeline::TaskStatus::State::Cached);

  ch.other.version_ = 2;
  auto g3 = ch.graph(io::Config(model::paper_schema()));
  st = pipeline::graph_status(g3, store);
  EXPECT_EQ(st[2].state, pipeline::TaskStatus::State::Stale);
  EXPECT_EQ(st[2].reasons.at(0), "stage version changed 1 -> 2");
}

TEST(Runner, UnknownTargetsAreRefused) {
  EXPECT_THROW(pipeline::TaskGraph::build(io::Config(model::paper_schema()), {"nope"}),
               pipeline::UnknownTarget);
}

TEST(Runner, ExportsAreWrittenFromFreshAndCachedArtifacts) {
  TempDir dir;
  struct Exporting : CountingStage {
    Exporting() : CountingStage("figdemo", {}, {"scene.phi"}) {}
    bool has_exports() const override { return true; }
    std::vector<pipeline::ExportFile> exports(const io::ArtifactData& d) const override {
      std::string text = "value," + std::to_string(d.scalar("value")) + "\n";
      return {{"figdemo.csv", std::vector<std::uint8_t>(text.begin(), text.end())}};
    }
  } stage;
  pipeline::TaskGraph g([](const std::string&) { return nullptr; });
  g.add(stage, io::Config(model::paper_schema()));
  pipeline::ArtifactStore store(dir.path / "cache");
  std::ostringstream log;
  pipeline::ProgressBoard board(log, false);
  pipeline::RunOptions opt;
  opt.out_dir = dir.path / "out";
  auto s = pipeline::run_graph(g, store, opt, board);
  ASSERT_EQ(s.exported.size(), 1u);
  std::ifstream in(dir.path / "out" / "figdemo.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "value,0.800000");
  fs::remove(dir.path / "out" / "figdemo.csv");
  s = pipeline::run_graph(g, store, opt, board);  // cached: exported again
  EXPECT_EQ(s.cached, 1);
  EXPECT_TRUE(fs::exists(dir.path / "out" / "figdemo.csv"));
  EXPECT_EQ(stage.runs, 1);
}

// An input that disappears from the cache between being found and being
// read (another user cleaned the cache, a damaged file was removed) is made
// again, with everything it needs, instead of failing what depends on it.
TEST(Runner, AnInputThatVanishesMidRunIsRecomputed) {
  TempDir dir;
  CountingStage a("vanish_a", {}, {"scene.phi"});
  CountingStage b("vanish_b", {"vanish_a"}, {"scene.D"});
  CountingStage c("vanish_c", {"vanish_b"}, {});
  auto resolve = [&](const std::string& n) -> const pipeline::Stage* {
    return n == "vanish_a" ? &a : n == "vanish_b" ? &b : n == "vanish_c" ? &c : nullptr;
  };
  pipeline::TaskGraph g(resolve);
  const pipeline::Task& tc = g.add(c, io::Config(model::paper_schema()));
  const pipeline::Task* tb = tc.inputs.at("vanish_b");
  const pipeline::Task* ta = tb->inputs.at("vanish_a");
  pipeline::ArtifactStore store(dir.path);
  std::ostringstream log;
  pipeline::ProgressBoard board(log, false);
  pipeline::RunOptions opt;
  ASSERT_TRUE(pipeline::run_graph(g, store, opt, board).ok());
  // Both upstream artifacts go; c is asked for again (forced).
  fs::remove(store.path_for("vanish_b", tb->key));
  fs::remove(store.path_for("vanish_a", ta->key));
  const auto out = pipeline::compute_task(tc, g, store, opt, board, true);
  EXPECT_EQ(out.kind, pipeline::TaskOutcome::Kind::Computed) << out.message;
  EXPECT_EQ(a.runs, 2);
  EXPECT_EQ(b.runs, 2);
  EXPECT_EQ(c.runs, 2);
  EXPECT_EQ(store.check("vanish_a", ta->key), pipeline::ArtifactState::Valid);
  EXPECT_NE(log.str().find("vanished from the cache; recomputing it"), std::string::npos)
      << log.str();
}

// The overall line counts what a run did; quiet keeps only what needs
// attention (a failure) and drops the per-task and overall lines.
TEST(Runner, TheOverallLineCountsTasksAndQuietShowsOnlyFailures) {
  EXPECT_EQ(pipeline::overall_progress_line(3, 7, 1, 2, 0, 2, 65.0),
            "granudrag: 3/7 tasks done (1 cached, 2 computed), 2 running, ETA 1m05s");
  EXPECT_EQ(pipeline::overall_progress_line(7, 7, 1, 5, 1, 0, 3.0),
            "granudrag: 7/7 tasks done (1 cached, 5 computed, 1 failed)");
  EXPECT_EQ(pipeline::overall_progress_line(0, 2, 0, 0, 0, 1, -1.0),
            "granudrag: 0/2 tasks done (0 cached, 0 computed), 1 running");

  TempDir dir;
  CountingStage a("overall_a", {}, {"scene.phi"});
  CountingStage b("overall_b", {"overall_a"}, {"scene.D"});
  auto resolve = [&](const std::string& n) -> const pipeline::Stage* {
    return n == "overall_a" ? &a : n == "overall_b" ? &b : nullptr;
  };
  pipeline::TaskGraph g(resolve);
  g.add(b, io::Config(model::paper_schema()));
  pipeline::ArtifactStore store(dir.path);
  pipeline::RunOptions opt;
  {
    std::ostringstream log;
    {
      pipeline::ProgressBoard board(log, false);
      ASSERT_TRUE(pipeline::run_graph(g, store, opt, board).ok());
    }
    EXPECT_NE(log.str().find("overall_b: computed"), std::string::npos) << log.str();
    EXPECT_NE(log.str().find("granudrag: 2/2 tasks done (0 cached, 2 computed) in "),
              std::string::npos)
        << log.str();
  }
  {
    std::ostringstream log;
    {
      pipeline::ProgressBoard board(log, false);
      board.set_quiet(true);
      ASSERT_TRUE(pipeline::run_graph(g, store, opt, board).ok());
      board.warn("a warning");
    }
    EXPECT_EQ(log.str(), "a warning\n");
  }
}
