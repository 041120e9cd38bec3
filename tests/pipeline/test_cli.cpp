// The granudrag command as a user runs it: exit codes, messages, caching.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>

#include "test_support.h"

using granudrag::testing::TempDir;
namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string output;
};

// granudrag ARGS (stdout and stderr), run under `env_prefix` (e.g. "env
// PATH=/nonexistent") when given.
Result sh(const std::string& args, const std::string& env_prefix = "") {
  std::string cmd = env_prefix + (env_prefix.empty() ? "" : " ") +
                    std::string(GRANUDRAG_BINARY_DIR) + "/granudrag " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const std::string kPaper = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/paper.yaml";

}  // namespace

TEST(Cli, HelpExitsZeroAndNamesTheCommands) {
  Result r = sh("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* c : {"run", "status", "show"}) EXPECT_TRUE(contains(r.output, c));
  EXPECT_EQ(sh("run --help").code, 0);
  EXPECT_TRUE(contains(sh("run --help").output, "--force"));
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(sh("").code, 2);
  EXPECT_EQ(sh("frobnicate").code, 2);
  EXPECT_EQ(sh("run").code, 2);
  TempDir dir;
  Result r = sh("run " + kPaper + " --target nope --cache " + dir.path.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, "unknown target 'nope'")) << r.output;
}

// A mistyped command or target names the nearest one.
TEST(Cli, MistypedCommandsAndTargetsSuggestTheNearest) {
  Result cmd = sh("rnu " + kPaper);
  EXPECT_EQ(cmd.code, 2);
  EXPECT_TRUE(contains(cmd.output, "unknown command 'rnu'; did you mean 'run'?")) << cmd.output;
  Result far = sh("frobnicate");
  EXPECT_FALSE(contains(far.output, "did you mean")) << far.output;
  TempDir dir;
  Result target = sh("status " + kPaper + " --target stedy --cache " + dir.path.string());
  EXPECT_EQ(target.code, 2);
  EXPECT_TRUE(contains(target.output, "did you mean 'steady'?")) << target.output;
  Result table = sh("table fitt --cache " + dir.path.string());
  EXPECT_EQ(table.code, 2);
  EXPECT_TRUE(contains(table.output, "did you mean 'fit'?")) << table.output;
}

// --version names the commit this binary was built from (and the sidecar
// of every artifact carries the same).
TEST(Cli, VersionNamesTheCommitCompilerAndEngine) {
  Result r = sh("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.output, "granudrag 0.")) << r.output;
  for (const char* k : {"git_commit: ", "git_dirty: ", "compiler: GCC", "engine_isa: x86-64"})
    EXPECT_TRUE(contains(r.output, k)) << k << "\n" << r.output;
  // In a checkout the commit is one of the repository's, HEAD or an
  // ancestor of it (a commit made after the build leaves the binary one
  // behind until the next build); from a tarball it says "unknown".
  const std::string git = "git -C " + std::string(GRANUDRAG_SOURCE_DIR);
  if (std::system((git + " rev-parse HEAD >/dev/null 2>&1").c_str()) == 0) {
    const auto at = r.output.find("git_commit: ");
    ASSERT_NE(at, std::string::npos) << r.output;
    const std::string commit = r.output.substr(at + 12, 40);
    EXPECT_EQ(commit.find_first_not_of("0123456789abcdef"), std::string::npos) << r.output;
    EXPECT_EQ(std::system((git + " merge-base --is-ancestor " + commit + " HEAD").c_str()), 0)
        << commit << " is not HEAD or an ancestor of it";
  }
}

// SLURM without SLURM: with neither squeue nor sbatch on PATH the run
// stops at once with the reason; a dry run needs neither and prints the
// sbatch command of every task it would submit, in dependency order,
// submitting and writing nothing.
TEST(Cli, SlurmDryRunAndNoSlurmFailFast) {
  TempDir dir;
  const std::string cache = (dir.path / "cache").string();
  auto without_slurm = [](const std::string& args) { return sh(args, "env PATH=/nonexistent"); };
  const auto t0 = std::chrono::steady_clock::now();
  Result none = without_slurm("run " + kPaper + " --target pack --executor slurm --cache " + cache);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  EXPECT_EQ(none.code, 1);
  EXPECT_TRUE(contains(none.output, "no SLURM here: squeue or sbatch is not on PATH"))
      << none.output;
  Result dry =
      without_slurm("run " + kPaper + " --target pack --executor slurm --dry-run --cache " + cache);
  EXPECT_EQ(dry.code, 0) << dry.output;
  // size runs on the submitting node; pack waits for it.
  EXPECT_TRUE(contains(dry.output, "slurm dry run: size (computed on the submitting node)"))
      << dry.output;
  EXPECT_TRUE(contains(dry.output, "slurm dry run: pack (submitted once size completed"))
      << dry.output;
  EXPECT_TRUE(contains(dry.output,
                       "1 job(s) would be submitted, 1 task(s) computed on the submitting node; "
                       "none was"))
      << dry.output;
  EXPECT_FALSE(fs::exists(dir.path / "cache" / "size"));
  EXPECT_FALSE(fs::exists(dir.path / "cache" / "slurm"));
  EXPECT_EQ(sh("run " + kPaper + " --target size --dry-run --cache " + cache).code, 2);

  // Three packings ready at once go as one array, with the stage's
  // resources from the config (slurm.pack.*) and --sbatch-arg after them.
  const std::string three = (dir.path / "three.yaml").string();
  std::ofstream(three) << "extends: " << kPaper << "\nslurm:\n  pack:\n    minutes: 12.5\n"
                       << "experiments:\n  packs:\n    target: pack\n    grid:\n"
                       << "      pack.seed: [1, 2, 3]\n";
  ASSERT_EQ(sh("run " + three + " --target size --cache " + cache).code, 0);
  Result arr = without_slurm("run " + three + " --target packs --executor slurm --dry-run " +
                             "--sbatch-arg=--qos=short --cache " + cache);
  EXPECT_EQ(arr.code, 0) << arr.output;
  EXPECT_TRUE(std::regex_search(
      arr.output, std::regex("slurm dry run: pack, pack\\[pack.seed=2\\], "
                             "pack\\[pack.seed=3\\] \\(inputs cached: submitted at once, as one "
                             "array of 3\\)")))
      << arr.output;
  EXPECT_TRUE(std::regex_search(
      arr.output,
      std::regex("sbatch --parsable --job-name=gda-[0-9a-f]{16}-[0-9a-f]{6} --array=0-2 "
                 "--output=/dev/null --cpus-per-task=1 --time=13 --mem=2048 '--qos=short' "
                 "--wrap='set -- [0-9a-f]{64} ")))
      << arr.output;
  EXPECT_TRUE(contains(arr.output, "3 job(s) would be submitted, 0 task(s) computed"))
      << arr.output;
  EXPECT_FALSE(fs::exists(dir.path / "cache" / "slurm"));
}

TEST(Cli, ConfigErrorExitsTwoAndWritesNothing) {
  TempDir dir;
  std::string cfg = (dir.path / "bad.yaml").string();
  std::ofstream(cfg) << "extends: " << kPaper << "\nscene:\n  phi: 0.95\n";
  Result r = sh("run " + cfg + " --cache " + (dir.path / "cache").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.output, cfg + ":3: scene.phi = 0.95 is out of range")) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "cache" / "size"));
}

TEST(Cli, RunTwiceComputesOnceAndShowReadsTheArtifact) {
  TempDir dir;
  std::string cache = (dir.path / "cache").string();
  Result first = sh("run " + kPaper + " --target size --cache " + cache);
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_TRUE(contains(first.output, "size: computed " + cache + "/size/")) << first.output;
  Result second = sh("run " + kPaper + " --target size --cache " + cache);
  EXPECT_EQ(second.code, 0);
  EXPECT_TRUE(contains(second.output, "nothing to compute")) << second.output;
  EXPECT_TRUE(contains(second.output, "0 computed, 1 cached")) << second.output;

  Result status = sh("status " + kPaper + " --target size --cache " + cache);
  EXPECT_EQ(status.code, 0);
  EXPECT_TRUE(contains(status.output, "cached\tsize")) << status.output;
  Result status_json = sh("status " + kPaper + " --target size --json --cache " + cache);
  ASSERT_EQ(status_json.code, 0) << status_json.output;
  const auto sj = nlohmann::json::parse(status_json.output);
  EXPECT_EQ(sj["counts"]["cached"], 1);
  EXPECT_EQ(sj["tasks"][0]["stage"], "size");
  EXPECT_EQ(sj["tasks"][0]["state"], "cached");

  // The table of the stage: its keys and results, filtered.
  Result table = sh("table size --json --cache " + cache);
  ASSERT_EQ(table.code, 0) << table.output;
  const auto tj = nlohmann::json::parse(table.output);
  ASSERT_EQ(tj.size(), 1u);
  EXPECT_EQ(tj[0]["scene.phi"], 0.8);
  EXPECT_NEAR(tj[0]["L"].get<double>(), 62.6577687, 1e-6);
  for (const auto& [phi, rows] : {std::pair<const char*, std::size_t>{"0.80", 1u}, {"0.82", 0u}}) {
    Result where =
        sh("table size --json --where scene.phi=" + std::string(phi) + " --cache " + cache);
    ASSERT_EQ(where.code, 0) << where.output;
    EXPECT_EQ(nlohmann::json::parse(where.output).size(), rows) << where.output;
  }
  Result misspelt = sh("table size --where scene.ph=0.8 --cache " + cache);
  EXPECT_EQ(misspelt.code, 2);
  EXPECT_TRUE(contains(misspelt.output, "did you mean scene.phi?")) << misspelt.output;
  // The provenance sidecar names the program that computed the artifact.

  std::string path;
  for (const auto& f : std::filesystem::directory_iterator(cache + "/size"))
    if (f.path().extension() == ".h5") path = f.path().string();
  const fs::path sidecar = fs::path(path).replace_extension(".run.json");
  std::ifstream sidecar_in(sidecar);
  const std::string sidecar_text((std::istreambuf_iterator<char>(sidecar_in)),
                                 std::istreambuf_iterator<char>());
  const auto run = nlohmann::json::parse(sidecar_text);
  EXPECT_TRUE(run["software"]["git_commit"].is_string()) << run.dump();
  EXPECT_TRUE(run["software"]["engine_isa"].is_string()) << run.dump();
  Result show = sh("show " + path + " --json");
  ASSERT_EQ(show.code, 0) << show.output;
  auto j = nlohmann::json::parse(show.output);
  EXPECT_NEAR(j["summary"]["L"].get<double>(), 62.6577687, 1e-6);
  EXPECT_EQ(j["summary"]["N_wall"].get<int>(), 124);
  EXPECT_TRUE(j["content_intact"].get<bool>());
  EXPECT_EQ(j["manifest"]["stage"], "size");
  // By key prefix, too.
  std::string key = std::filesystem::path(path).stem().string();
  Result by_key = sh("show " + key.substr(0, 10) + " --cache " + cache);
  EXPECT_EQ(by_key.code, 0) << by_key.output;
  EXPECT_TRUE(contains(by_key.output, "scene.phi = 0.8"));
}

TEST(Cli, StatusExplainsAStaleTask) {
  TempDir dir;
  std::string cache = (dir.path / "cache").string();
  ASSERT_EQ(sh("run " + kPaper + " --target size --cache " + cache).code, 0);
  std::string cfg = (dir.path / "phi.yaml").string();
  std::ofstream(cfg) << "extends: " << kPaper << "\nscene:\n  phi: 0.82\n";
  Result r = sh("status " + cfg + " --target size --cache " + cache);
  EXPECT_EQ(r.code, 0);
  EXPECT_TRUE(contains(r.output, "stale\tsize")) << r.output;
  EXPECT_TRUE(contains(r.output, "key scene.phi changed 0.8 -> 0.82")) << r.output;
}

// What the keys alone show wrong is refused before anything runs: exit 2,
// file:line, key and value, and not one artifact written (the stages would
// have found each of these only once their upstream was computed).
TEST(Cli, ProblemsTheKeysShowAreRefusedBeforeAnythingRuns) {
  TempDir dir;
  const std::string ci = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";
  struct Case {
    std::string yaml, expect, target = "drag";
  };
  const std::vector<Case> cases = {
      {"scene:\n  Delta: 90.0\n", "bad.yaml:3: scene.Delta = 90.0 (box 62.0 d x"},
      {"scene:\n  phi: 0.89\n", "bad.yaml:3: scene.phi = 0.89 is above what this bidisperse mix"},
      {"scene:\n  N: 10\n", "bad.yaml:3: scene.N = 10 with scene.phi = 0.8: the system size"},
      {"integration:\n  dt: 0.5\n",
       "bad.yaml:3: integration.dt = 0.5: time step dt = 0.5 t0 is "
       "beyond the stability bound"},
      {"drag:\n  force: 5.0\n", "bad.yaml:3: drag.force = 5.0 is out of range"},
      {"experiments:\n  sweep:\n    target: drag\n    grid:\n      scene.Delta: [20.0, 95.0]\n",
       "(experiment sweep): scene.Delta = 95.0", "sweep"},
  };
  for (const auto& c : cases) {
    const std::string path = (dir.path / "bad.yaml").string();
    std::ofstream(path) << "extends: " << ci << "\n" << c.yaml;
    const fs::path cache = dir.path / "cache";
    Result r = sh("run " + path + " --target " + c.target + " --cache " + cache.string() +
                  " --out " + (dir.path / "out").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(contains(r.output, c.expect)) << r.output;
    std::size_t artifacts = 0;
    if (fs::exists(cache))
      for (const auto& e : fs::recursive_directory_iterator(cache))
        artifacts += e.path().extension() == ".h5";
    EXPECT_EQ(artifacts, 0u) << c.yaml;
  }
}

// A complete cache on a read-only file system (a published cache, a shared
// folder): run (which exports the figure), status, show and report read it
// and write nothing into it; a task that must compute fails with the reason.
// Read-only by a bind mount in a private mount namespace (root ignores file
// modes), or by file modes for a user who is not root.
TEST(Cli, AReadOnlyCompleteCacheIsReadAndExported) {
  TempDir dir;
  const std::string ci = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";
  const fs::path cache = dir.path / "cache";
  Result made = sh("run " + ci + " --target fig1 --cache " + cache.string() + " --out " +
                   (dir.path / "first").string());
  ASSERT_EQ(made.code, 0) << made.output;
  const std::string bin = std::string(GRANUDRAG_BINARY_DIR) + "/granudrag";
  const std::string out = (dir.path / "out").string();
  const std::string log = (dir.path / "log").string();
  const std::string commands =
      bin + " run " + ci + " --target fig1 --cache " + cache.string() + " --out " + out + " > " +
      log + ".run 2>&1; echo $? >> " + log + ".run; " + bin + " status " + ci +
      " --target fig1 --cache " + cache.string() + " > " + log + ".status 2>&1; echo $? >> " + log +
      ".status; " + bin + " report " + ci + " --cache " + cache.string() + " --out " + out + " > " +
      log + ".report 2>&1; echo $? >> " + log + ".report; " + bin + " run " + ci +
      " --target pack --force pack --cache " + cache.string() + " > " + log +
      ".compute 2>&1; echo $? >> " + log + ".compute";
  std::string wrapped;
  if (::geteuid() == 0) {
    wrapped = "unshare -rm sh -c 'mount --bind " + cache.string() + " " + cache.string() +
              " && mount -o remount,bind,ro " + cache.string() + " " + cache.string() + " && " +
              commands + "' 2>/dev/null";
  } else {
    wrapped =
        "chmod -R a-w " + cache.string() + " && (" + commands + "); chmod -R u+w " + cache.string();
  }
  if (std::system(wrapped.c_str()) != 0 || !fs::exists(log + ".run"))
    GTEST_SKIP() << "cannot make the cache read-only here (no private mount namespace)";
  auto read = [](const std::string& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string run = read(log + ".run"), status = read(log + ".status");
  const std::string report = read(log + ".report"), compute = read(log + ".compute");
  EXPECT_TRUE(contains(run, "0 computed")) << run;
  EXPECT_TRUE(run.size() >= 2 && run.substr(run.size() - 2) == "0\n") << run;
  EXPECT_TRUE(fs::exists(dir.path / "out" / "fig1.png"));
  EXPECT_TRUE(status.size() >= 2 && status.substr(status.size() - 2) == "0\n") << status;
  EXPECT_TRUE(report.size() >= 2 && report.substr(report.size() - 2) == "0\n") << report;
  EXPECT_TRUE(fs::exists(dir.path / "out" / "reproduction.md"));
  EXPECT_TRUE(contains(compute, "Read-only file system") || contains(compute, "Permission denied"))
      << compute;
  EXPECT_TRUE(compute.size() >= 2 && compute.substr(compute.size() - 2) == "1\n") << compute;
}

// A folder on the command line that cannot be used is a usage error (exit
// 2) naming the folder and the system's reason, not a failed run.
TEST(Cli, AnUnusableCacheFolderIsAUsageErrorWithItsReason) {
  const std::string ci = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";
  Result r = sh("run " + ci + " --target size --cache /proc/no-such-dir/cache");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_TRUE(contains(r.output, "cannot use '/proc/no-such-dir/cache': No such file or directory"))
      << r.output;
}
