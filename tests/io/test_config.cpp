// Config loading: every class of error names file:line, key, value and range.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/config.h"
#include "model/parameters.h"

using granudrag::io::Config;
using granudrag::io::ConfigError;
using granudrag::io::load_config;
using granudrag::io::parse_config;
using granudrag::model::paper_schema;

namespace {

std::string error_of(const std::string& yaml, const std::string& name = "bad.yaml") {
  try {
    parse_config(yaml, name, paper_schema());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("granudrag-config-" + std::to_string(::getpid()) + "-" +
            std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return (path / name).string();
  }
};

}  // namespace

TEST(Config, DefaultsAreThePapersValues) {
  Config c(paper_schema());
  EXPECT_EQ(c.integer("scene.N"), 4000);
  EXPECT_DOUBLE_EQ(c.real("scene.phi"), 0.80);
  EXPECT_DOUBLE_EQ(c.real("scene.aspect_ratio"), 1.5);
  EXPECT_DOUBLE_EQ(c.real("scene.D"), 10.0);
  EXPECT_EQ(c.integer("scene.N_intruder"), 2);
  EXPECT_DOUBLE_EQ(c.real("contact.mu"), 0.2);
  EXPECT_DOUBLE_EQ(c.real("bottom.mu_b"), 0.2);
  EXPECT_DOUBLE_EQ(c.real("bottom.g"), 1e-4);
  EXPECT_DOUBLE_EQ(c.real("contact.k_t"), c.real("contact.k_n"));
  EXPECT_DOUBLE_EQ(c.real("contact.eta_t"), c.real("contact.eta_n"));
}

TEST(Config, PaperConfigsLoadAndProfilesExtendThePaper) {
  const std::string dir = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/";
  Config paper = load_config(dir + "paper.yaml", paper_schema());
  EXPECT_DOUBLE_EQ(paper.real("scene.phi"), 0.80);
  EXPECT_EQ(paper.location("scene.phi").file, dir + "paper.yaml");
  EXPECT_GT(paper.location("scene.phi").line, 0);
  for (const char* profile : {"quick.yaml", "ci.yaml"}) {
    Config c = load_config(dir + profile, paper_schema());
    ASSERT_EQ(c.files().size(), 2u) << profile;
    EXPECT_EQ(c.files().back(), dir + profile);
    EXPECT_DOUBLE_EQ(c.real("scene.phi"), paper.real("scene.phi"));
  }
}

TEST(Config, UnknownKeyNamesFileLineColumnAndNearestKey) {
  std::string e = error_of("scene:\n  N: 4000\n  ph: 0.8\n");
  EXPECT_TRUE(contains(e, "bad.yaml:3:3: unknown key 'scene.ph'")) << e;
  EXPECT_TRUE(contains(e, "did you mean 'scene.phi'?")) << e;
  std::string e2 = error_of("contact:\n  mu_b: 0.2\n");
  EXPECT_TRUE(contains(e2, "bad.yaml:2:3: unknown key 'contact.mu_b'")) << e2;
  EXPECT_TRUE(contains(e2, "did you mean 'bottom.mu_b'?")) << e2;
  std::string e3 = error_of("scnee:\n  phi: 0.8\n");
  EXPECT_TRUE(contains(e3, "bad.yaml:1:1: unknown section 'scnee'; did you mean 'scene'?")) << e3;
}

TEST(Config, WrongTypeNamesLineValueAndExpectedType) {
  std::string e = error_of("scene:\n  N_intruder: two\n");
  EXPECT_TRUE(contains(e, "bad.yaml:2: scene.N_intruder = 'two' has the wrong type")) << e;
  EXPECT_TRUE(contains(e, "expected an integer")) << e;
  EXPECT_TRUE(contains(e, "1 <= N_intruder <= 3")) << e;
  std::string e2 = error_of("scene:\n  N: 4000.5\n");
  EXPECT_TRUE(contains(e2, "bad.yaml:2: scene.N = '4000.5' has the wrong type")) << e2;
  std::string e3 = error_of("drag:\n  force: [0.02]\n");
  EXPECT_TRUE(contains(e3, "drag.force = a list has the wrong type: expected a number")) << e3;
  std::string e4 = error_of("contact:\n  rotation: maybe\n");
  EXPECT_TRUE(contains(e4, "contact.rotation = 'maybe' has the wrong type")) << e4;
  std::string e5 = error_of("bottom:\n  law: viscous\n");
  EXPECT_TRUE(contains(
      e5, "bad.yaml:2: bottom.law = \"viscous\" is not one of the allowed values: implicit, sign"))
      << e5;
}

TEST(Config, OutOfRangeValuesNameLineValueAndRange) {
  struct Case {
    std::string yaml, expect;
  };
  std::vector<Case> cases = {
      {"scene:\n  phi: 0.95\n",
       "bad.yaml:2: scene.phi = 0.95 is out of range: allowed 0.0 < phi < 0.9"},
      {"scene:\n  phi: 0\n", "scene.phi = 0.0 is out of range: allowed 0.0 < phi < 0.9"},
      {"scene:\n  N_intruder: 0\n",
       "bad.yaml:2: scene.N_intruder = 0 is out of range: allowed 1 <= N_intruder <= 3"},
      {"bottom:\n  mu_b: -0.1\n",
       "bad.yaml:2: bottom.mu_b = -0.1 is out of range: allowed 0.0 <= mu_b"},
      {"contact:\n  mu: -1\n", "contact.mu = -1.0 is out of range: allowed 0.0 <= mu"},
      {"contact:\n  k_n: -1\n", "contact.k_n = -1.0 is out of range: allowed 0.0 < k_n"},
      {"contact:\n  k_t: -2\n", "contact.k_t = -2.0 is out of range: allowed 0.0 <= k_t"},
      {"scene:\n  intruder_density: -1\n",
       "scene.intruder_density = -1.0 is out of range: allowed 0.0 < intruder_density"},
      {"integration:\n  dt: -0.01\n",
       "bad.yaml:2: integration.dt = -0.01 is out of range: allowed 0.0 <= dt"},
      {"drag:\n  force: -0.01\n",
       "bad.yaml:2: drag.force = -0.01 is out of range: allowed 0.0 < force"},
      {"experiments:\n  fig2:\n    target: size\n    grid:\n      drag.force: []\n",
       "bad.yaml:5:7: experiment fig2: grid.drag.force must be a non-empty list of values"},
      {"experiments:\n  fig2:\n    target: size\n    grid:\n      drag.force: [0.02, -0.01]\n",
       "bad.yaml:5: drag.force = -0.01 is out of range: allowed 0.0 < force"},
      {"scene:\n  phi: .nan\n", "scene.phi = '.nan' has the wrong type"},
  };
  for (const auto& c : cases) {
    std::string e = error_of(c.yaml);
    EXPECT_TRUE(contains(e, c.expect)) << "yaml:\n" << c.yaml << "got: " << e;
  }
}

TEST(Config, DeltaMustExceedDWithTwoOrThreeIntruders) {
  std::string e = error_of("scene:\n  N_intruder: 2\n  D: 10\n  Delta: 8\n");
  EXPECT_TRUE(contains(e, "bad.yaml:4: scene.Delta = 8.0 is out of range")) << e;
  EXPECT_TRUE(contains(e, "Delta > D = 10.0")) << e;
  EXPECT_TRUE(contains(error_of("scene:\n  N_intruder: 3\n  Delta: 10\n"), "Delta > D"));
  // One intruder: Delta plays no role and may be anything positive.
  EXPECT_EQ(error_of("scene:\n  N_intruder: 1\n  Delta: 8\n"), "");
}

TEST(Config, EveryProblemIsReportedAtOnce) {
  try {
    parse_config("scene:\n  phi: 2\n  N: x\ncontact:\n  muu: 1\n", "bad.yaml", paper_schema());
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.problems().size(), 3u) << e.what();
  }
}

TEST(Config, SyntaxErrorNamesLine) {
  std::string e = error_of("scene:\n  phi: [0.8\n  N: 4\n");
  EXPECT_TRUE(contains(e, "bad.yaml:")) << e;
  EXPECT_TRUE(contains(e, "YAML syntax error")) << e;
}

TEST(Config, ExtendsOverridesOnlyWhatDiffers) {
  TempDir dir;
  dir.write("base.yaml", "scene:\n  phi: 0.78\n  D: 12\ncontact:\n  mu: 0.3\n");
  std::string child = dir.write("child.yaml", "extends: base.yaml\nscene:\n  phi: 0.82\n");
  Config c = load_config(child, paper_schema());
  EXPECT_DOUBLE_EQ(c.real("scene.phi"), 0.82);
  EXPECT_DOUBLE_EQ(c.real("scene.D"), 12.0);
  EXPECT_DOUBLE_EQ(c.real("contact.mu"), 0.3);
  EXPECT_EQ(c.location("scene.phi").file, child);
  EXPECT_EQ(c.location("scene.phi").line, 3);
  EXPECT_EQ(c.location("scene.D").file, (dir.path / "base.yaml").string());
  EXPECT_EQ(c.location("scene.N").file, "");  // default
}

TEST(Config, ExtendsErrorsAreReportedInTheFileThatHasThem) {
  TempDir dir;
  dir.write("base.yaml", "scene:\n  phi: 0.99\n");
  std::string child = dir.write("child.yaml", "extends: base.yaml\n");
  try {
    load_config(child, paper_schema());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), (dir.path / "base.yaml").string() + ":2: scene.phi = 0.99"))
        << e.what();
  }
  std::string missing = dir.write("missing.yaml", "extends: nowhere.yaml\n");
  try {
    load_config(missing, paper_schema());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "nowhere.yaml': no such file")) << e.what();
  }
  dir.write("a.yaml", "extends: b.yaml\n");
  std::string b = dir.write("b.yaml", "extends: a.yaml\n");
  try {
    load_config(b, paper_schema());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "forms a cycle")) << e.what();
  }
}

TEST(Config, OverridesAreValidatedToo) {
  Config c(paper_schema());
  Config d = c.with({{"scene.phi", 0.82}}, "sweep");
  EXPECT_DOUBLE_EQ(d.real("scene.phi"), 0.82);
  EXPECT_DOUBLE_EQ(c.real("scene.phi"), 0.80);
  EXPECT_THROW(c.with({{"scene.phi", 0.95}}, "sweep"), ConfigError);
  EXPECT_THROW(c.with({{"scene.Delta", 5.0}}, "sweep"), ConfigError);
  EXPECT_THROW(c.with({{"scene.nope", 5.0}}, "sweep"), ConfigError);
}

TEST(Config, ExperimentsExpandToTheCartesianProductOfTheirGrid) {
  Config c = parse_config(
      "experiments:\n"
      "  drag_law:\n"
      "    target: size\n"
      "    grid:\n"
      "      scene.Delta: [15, 20]\n"
      "      scene.phi: [0.78, 0.80, 0.82]\n"
      "    fixed:\n"
      "      contact:\n"
      "        mu: 0.3\n",
      "exp.yaml", paper_schema());
  ASSERT_EQ(c.experiments().size(), 1u);
  const auto& e = c.experiments().at("drag_law");
  EXPECT_EQ(e.target, "size");
  EXPECT_EQ(e.location.str(), "exp.yaml:2:3");
  auto points = e.points();
  ASSERT_EQ(points.size(), 6u);
  EXPECT_DOUBLE_EQ(std::get<double>(points[0].at("scene.Delta")), 15.0);
  EXPECT_DOUBLE_EQ(std::get<double>(points[0].at("scene.phi")), 0.78);
  EXPECT_DOUBLE_EQ(std::get<double>(points[5].at("scene.Delta")), 20.0);
  EXPECT_DOUBLE_EQ(std::get<double>(points[5].at("scene.phi")), 0.82);
  for (const auto& p : points) EXPECT_DOUBLE_EQ(std::get<double>(p.at("contact.mu")), 0.3);
  // The experiment does not change the base values.
  EXPECT_DOUBLE_EQ(c.real("contact.mu"), 0.2);
}

TEST(Config, ExperimentValuesAreValidatedWithTheirLocation) {
  std::string e = error_of(
      "experiments:\n  sweep:\n    target: size\n    grid:\n      scene.phi: [0.8, 0.95]\n");
  EXPECT_TRUE(contains(e, "bad.yaml:5: scene.phi = 0.95 is out of range")) << e;
  std::string e2 =
      error_of("experiments:\n  sweep:\n    target: size\n    grid:\n      scene.ph: [0.8]\n");
  EXPECT_TRUE(contains(e2, "bad.yaml:5:7: unknown key 'scene.ph'; did you mean 'scene.phi'?"))
      << e2;
  std::string e3 = error_of("experiments:\n  sweep:\n    grid:\n      scene.phi: [0.8]\n");
  EXPECT_TRUE(contains(e3, "experiment sweep needs a target stage")) << e3;
  std::string e4 =
      error_of("experiments:\n  sweep:\n    target: size\n    grid:\n      scene.phi: []\n");
  EXPECT_TRUE(contains(e4, "must be a non-empty list")) << e4;
  std::string e5 = error_of("experiments:\n  sweep:\n    target: size\n    gird: {}\n");
  EXPECT_TRUE(contains(e5, "unknown or malformed field 'gird'")) << e5;
}

TEST(Config, AnExtendingConfigReplacesAnExperimentByName) {
  TempDir dir;
  dir.write("base.yaml",
            "experiments:\n  a:\n    target: size\n    grid:\n      scene.phi: [0.78, 0.8]\n"
            "  b:\n    target: size\n    grid:\n      scene.D: [8, 12]\n");
  std::string child =
      dir.write("child.yaml",
                "extends: base.yaml\nexperiments:\n  a:\n    target: size\n    grid:\n"
                "      scene.phi: [0.8]\n");
  Config c = load_config(child, paper_schema());
  ASSERT_EQ(c.experiments().size(), 2u);
  EXPECT_EQ(c.experiments().at("a").points().size(), 1u);
  EXPECT_EQ(c.experiments().at("b").points().size(), 2u);
}

// What YAML would let through silently, or a reader would crash on, refused
// with the file and line of each cause.
TEST(Config, DuplicateKeysSectionsAndExtendsAreRefusedWithBothLines) {
  EXPECT_TRUE(contains(error_of("scene:\n  phi: 0.8\n  phi: 0.82\n"),
                       "bad.yaml:3:3: 'scene.phi' is given twice in one mapping (first at "
                       "bad.yaml:2:3)"));
  EXPECT_TRUE(contains(error_of("scene:\n  phi: 0.8\ndrag:\n  force: 0.02\nscene:\n  N: 4000\n"),
                       "bad.yaml:5:1: 'scene' is given twice in one mapping (first at "
                       "bad.yaml:1:1)"));
  EXPECT_TRUE(contains(error_of("extends: a.yaml\nextends: b.yaml\n"),
                       "bad.yaml:2:1: 'extends' is given twice"));
  EXPECT_TRUE(contains(error_of("experiments:\n  x:\n    target: steady\n    target: drag\n"),
                       "bad.yaml:4:5: 'experiments.x.target' is given twice"));
  EXPECT_TRUE(contains(
      error_of("experiments:\n  x:\n    target: steady\n    grid:\n      drag.force: [0.02]\n"
               "      drag.force: [0.03]\n"),
      "bad.yaml:6:7: 'experiments.x.grid.drag.force' is given twice"));
}

TEST(Config, EmptyFilesDirectoriesAndEmptyGridsAreRefused) {
  TempDir dir;
  for (const char* text : {"", "# only\n# comments\n", "\n\n"}) {
    const std::string p = dir.write("empty.yaml", text);
    try {
      load_config(p, paper_schema());
      FAIL() << "accepted '" << text << "'";
    } catch (const ConfigError& e) {
      EXPECT_TRUE(contains(e.what(), "empty.yaml: the config is empty")) << e.what();
    }
  }
  try {
    load_config(dir.path.string(), paper_schema());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "is a directory, not a config file")) << e.what();
  }
  const std::string ext = dir.write("ext.yaml", "extends: " + dir.path.string() + "\n");
  try {
    load_config(ext, paper_schema());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "ext.yaml:1:10: '")) << e.what();
    EXPECT_TRUE(contains(e.what(), "is a directory")) << e.what();
  }
  EXPECT_TRUE(contains(error_of("experiments:\n  x:\n    target: steady\n    grid: {}\n"),
                       "bad.yaml:4:5: experiment x: grid is empty"));
}

TEST(Config, QuotedNumbersAndBadUtf8AreRefusedWithTheirLine) {
  EXPECT_TRUE(contains(error_of("scene:\n  phi: \"0.80\"\n"),
                       "bad.yaml:2: scene.phi = \"0.80\" is a quoted string: expected a number"));
  EXPECT_TRUE(contains(error_of("scene:\n  N: '4000'\n"), "scene.N = \"4000\" is a quoted string"));
  EXPECT_TRUE(contains(error_of("fig3:\n  Delta: [15.0, \"20\"]\n"),
                       "fig3.Delta = \"20\" is a quoted string"));
  EXPECT_TRUE(contains(error_of("contact:\n  rotation: \"true\"\n"), "is a quoted string"));
  // A quoted string where a string is asked for is fine.
  EXPECT_EQ(error_of("bottom:\n  law: \"sign\"\n"), "");
  EXPECT_TRUE(contains(error_of("bottom:\n  law: caf\xe9\n"),
                       "bad.yaml:2:11: not valid UTF-8 (byte 0xe9)"));
  EXPECT_TRUE(
      contains(error_of("# \xc0\xaf overlong\n"), "bad.yaml:1:3: not valid UTF-8 (byte 0xc0)"));
  EXPECT_EQ(error_of("# caf\xc3\xa9 \xe2\x80\x94 fine\n"), "");
}

TEST(Config, EveryNumberHasAFiniteBoundAndRelatedKeysAreCheckedTogether) {
  for (const auto& spec : paper_schema().specs())
    if (spec.type != granudrag::io::ValueType::Bool &&
        spec.type != granudrag::io::ValueType::String) {
      ASSERT_TRUE(spec.range.min && spec.range.max) << spec.key;
      EXPECT_TRUE(std::isfinite(*spec.range.max)) << spec.key;
    }
  EXPECT_TRUE(contains(error_of("drag:\n  max_time: 1e308\n"),
                       "bad.yaml:2: drag.max_time = 1e+308 is out of range"));
  EXPECT_TRUE(contains(error_of("equilibrate:\n  max_time: 1e308\n"), "is out of range"));
  EXPECT_TRUE(contains(error_of("drag:\n  min_time: 9000.0\n  max_time: 8000.0\n"),
                       "bad.yaml:2: drag.min_time = 9000.0 is above drag.max_time = 8000.0 (set "
                       "at bad.yaml:3"));
  EXPECT_TRUE(contains(error_of("drag:\n  sample_interval: 1e-4\n  max_time: 1e6\n"),
                       "asks for 1e+10 samples; allowed at most 1e8"));
}

TEST(Config, ABadValueInABaseNamesTheLineThatSetsItAgain) {
  TempDir dir;
  dir.write("base.yaml", "scene:\n  phi: 0.99\n");
  const std::string child = dir.write("child.yaml", "extends: base.yaml\nscene:\n  phi: 0.8\n");
  try {
    load_config(child, paper_schema());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "base.yaml:2: scene.phi = 0.99 is out of range")) << e.what();
    EXPECT_TRUE(contains(e.what(), "child.yaml:3 sets it to 0.8")) << e.what();
  }
  // A rule across keys names where each of them was set.
  dir.write("d.yaml", "scene:\n  D: 25.0\n");
  const std::string over = dir.write("over.yaml", "extends: d.yaml\nscene:\n  Delta: 20.0\n");
  try {
    load_config(over, paper_schema());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "over.yaml:3: scene.Delta = 20.0 is out of range")) << e.what();
    EXPECT_TRUE(contains(e.what(), "(D set at " + (dir.path / "d.yaml").string() + ":2"))
        << e.what();
  }
}
