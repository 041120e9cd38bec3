// Artifact keys: canonical manifests, exact number printing, declared keys only.
#include <gtest/gtest.h>

#include <set>

#include "dem/params.h"
#include "model/parameters.h"
#include "pipeline/graph.h"
#include "pipeline/manifest.h"
#include "pipeline/stages/stages.h"

using namespace granudrag;
using pipeline::Manifest;

namespace {
std::string size_key(const std::string& yaml) {
  io::Config c = io::parse_config(yaml, "t.yaml", model::paper_schema());
  pipeline::TaskGraph g = pipeline::TaskGraph::build(c, {"size"});
  return g.tasks().front()->key;
}
}  // namespace

TEST(Manifest, CanonicalTextIsSortedAndPrintsNumbersExactly) {
  Manifest m;
  m.stage = "size";
  m.version = 3;
  m.params["scene.phi"] = 0.1;
  m.params["b.third"] = 1.0 / 3.0;
  m.params["a.count"] = std::int64_t{4000};
  m.params["c.g"] = 1e-4;
  m.params["d.flag"] = true;
  m.params["e.list"] = std::vector<double>{2.5e-2, 1.0};
  m.params["f.law"] = std::string("implicit");
  m.upstream["pack"] = "abc";
  EXPECT_EQ(m.canonical(),
            "{\"params\":{\"a.count\":4000,\"b.third\":0.3333333333333333,\"c.g\":1e-04,"
            "\"d.flag\":true,\"e.list\":[0.025,1.0],\"f.law\":\"implicit\","
            "\"scene.phi\":0.1},\"stage\":\"size\",\"upstream\":{\"pack\":\"abc\"},"
            "\"version\":3}");
  Manifest back = Manifest::parse(m.canonical());
  EXPECT_EQ(back.canonical(), m.canonical());
  EXPECT_EQ(back.key(), m.key());
  EXPECT_EQ(m.key().size(), 64u);
  // Every double round-trips: 0.1 + 0.2 is not 0.3 and must not print as it.
  Manifest n = m;
  n.params["scene.phi"] = 0.1 + 0.2;
  EXPECT_NE(n.key(), m.key());
  EXPECT_EQ(std::get<double>(Manifest::parse(n.canonical()).params["scene.phi"]), 0.1 + 0.2);
}

TEST(Manifest, KeyIsStableUnderReorderingOfYamlKeys) {
  std::string a = size_key("scene:\n  phi: 0.8\n  N: 4000\ncontact:\n  mu: 0.2\n");
  std::string b = size_key("contact:\n  mu: 0.2\nscene:\n  N: 4000\n  phi: 0.80\n");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, size_key(""));  // the same values as the defaults
}

TEST(Manifest, KeyChangesWithADeclaredKeyAndNotWithAnUndeclaredOne) {
  std::string base = size_key("");
  EXPECT_NE(size_key("scene:\n  phi: 0.82\n"), base);
  EXPECT_NE(size_key("scene:\n  N_intruder: 3\n"), base);
  EXPECT_NE(size_key("scene:\n  D: 12\n"), base);
  // Not read by the size stage:
  EXPECT_EQ(size_key("scene:\n  Delta: 15\n"), base);
  EXPECT_EQ(size_key("contact:\n  mu: 0.5\n"), base);
  EXPECT_EQ(size_key("bottom:\n  mu_b: 0.1\n"), base);
  EXPECT_EQ(size_key("run:\n  threads: 2\n"), base);
}

// contact.law came after the linear law's artifacts: at its default it
// stays out of the manifests (so the artifacts made before it keep their
// keys), any other value enters them; and every choice is a law the engine
// knows.
TEST(Manifest, TheContactLawEntersTheManifestOnlyOffItsDefault) {
  const auto task_of = [](const std::string& yaml, const std::string& stage) {
    io::Config c = io::parse_config(yaml, "t.yaml", model::paper_schema());
    pipeline::TaskGraph g = pipeline::TaskGraph::build(c, {stage});
    for (const auto& t : g.tasks())
      if (t->stage->name() == stage) return std::make_pair(t->key, t->manifest.canonical());
    return std::make_pair(std::string(), std::string());
  };
  const auto linear = task_of("", "equilibrate");
  const auto named = task_of("contact:\n  law: linear\n", "equilibrate");
  const auto hertz = task_of("contact:\n  law: hertz_mindlin\n", "equilibrate");
  EXPECT_EQ(named.first, linear.first);
  EXPECT_EQ(linear.second.find("contact.law"), std::string::npos) << linear.second;
  EXPECT_NE(hertz.first, linear.first);
  EXPECT_NE(hertz.second.find("\"contact.law\":\"hertz_mindlin\""), std::string::npos);
  // Upstream of the law, nothing changes.
  EXPECT_EQ(task_of("contact:\n  law: hertz_mindlin\n", "pack").first, task_of("", "pack").first);
  const io::ParamSpec* spec = model::paper_schema().find("contact.law");
  ASSERT_NE(spec, nullptr);
  for (const auto& choice : spec->choices)
    EXPECT_EQ(dem::contact_law_name(dem::contact_law_named(choice)), choice);
  EXPECT_THROW(io::parse_config("contact:\n  law: hooke\n", "t.yaml", model::paper_schema()),
               io::ConfigError);
}

TEST(Manifest, DifferencesNameTheChangedKeyAndUpstream) {
  Manifest a;
  a.stage = "pack";
  a.version = 1;
  a.params["scene.phi"] = 0.8;
  a.params["pack.seed"] = std::int64_t{1};
  a.upstream["size"] = "1111111111111111";
  Manifest b = a;
  b.params["scene.phi"] = 0.82;
  b.upstream["size"] = "2222222222222222";
  b.version = 2;
  auto d = pipeline::manifest_differences(a, b);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], "stage version changed 1 -> 2");
  EXPECT_EQ(d[1], "key scene.phi changed 0.8 -> 0.82");
  EXPECT_EQ(d[2], "upstream size changed (111111111111 -> 222222222222)");
  EXPECT_TRUE(pipeline::manifest_differences(a, a).empty());
}

TEST(Graph, SweepPointsShareTasksAndGetCanonicalLabels) {
  io::Config c = io::parse_config(
      "experiments:\n"
      "  phis:\n    target: size\n    grid:\n      scene.phi: [0.78, 0.8, 0.82]\n"
      "  friction:\n    target: size\n    grid:\n      contact.mu: [0.1, 0.3]\n",
      "t.yaml", model::paper_schema());
  pipeline::TaskGraph g = pipeline::TaskGraph::build(c, {"phis", "friction"});
  // phi 0.8 is the base point, and the size stage does not read contact.mu:
  // three distinct tasks in all.
  ASSERT_EQ(g.tasks().size(), 3u);
  EXPECT_EQ(g.tasks()[0]->label, "size[scene.phi=0.78]");
  EXPECT_EQ(g.tasks()[1]->label, "size");
  EXPECT_EQ(g.tasks()[2]->label, "size[scene.phi=0.82]");
  EXPECT_THROW(pipeline::TaskGraph::build(c, {"nope"}), pipeline::UnknownTarget);
}

TEST(Graph, AnExperimentWithAnUnknownStageOrABadPointIsAConfigError) {
  io::Config c =
      io::parse_config("experiments:\n  x:\n    target: sizes\n", "t.yaml", model::paper_schema());
  try {
    pipeline::TaskGraph::build(c, {});
    FAIL();
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:2:3: experiment x: unknown target stage 'sizes'"),
              std::string::npos)
        << e.what();
  }
  io::Config d = io::parse_config(
      "experiments:\n  x:\n    target: size\n    grid:\n      scene.Delta: [8, 15]\n", "t.yaml",
      model::paper_schema());
  try {
    pipeline::TaskGraph::build(d, {"x"});
    FAIL();
  } catch (const io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("Delta > D"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("experiment x"), std::string::npos) << e.what();
  }
}

TEST(Graph, WithoutTargetsTheExperimentsRunNotEveryStageAtTheBasePoint) {
  io::Config c = io::parse_config(
      "experiments:\n  phis:\n    target: size\n    grid:\n      scene.phi: [0.78, 0.82]\n",
      "t.yaml", model::paper_schema());
  pipeline::TaskGraph g = pipeline::TaskGraph::build(c, {});
  ASSERT_EQ(g.tasks().size(), 2u);
  EXPECT_EQ(g.tasks()[0]->label, "size[scene.phi=0.78]");
  EXPECT_EQ(g.tasks()[1]->label, "size[scene.phi=0.82]");
  // No experiments (and no figures registered here): every stage at the base point.
  pipeline::TaskGraph all = pipeline::TaskGraph::build(io::Config(model::paper_schema()), {});
  std::set<std::string> stages;
  for (const auto& t : all.tasks()) stages.insert(t->stage->name());
  EXPECT_EQ(stages.size(), pipeline::all_stages().size());
}
