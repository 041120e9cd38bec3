// The SLURM executor against a real one-node cluster on localhost.
//
// The ctest fixture slurm_cluster_start runs scripts/slurm-test-cluster.sh
// start CLUSTER_DIR before these tests, and slurm_cluster_stop stops the
// daemons after them, even when a test fails. When the cluster could not
// start (not root, no apt-get, the node never came up) the script leaves
// its reason in CLUSTER_DIR/skip-reason and every test that needs the
// cluster skips with it.
//
// The tests run the real `granudrag` executable on overlays of the ci
// profile with short drag runs (about a second per task here), each into
// its own temporary cache, and check what a user would: the same bytes as a
// local run, a failing job reported with its id and log, nothing computed
// twice across an interrupted submitter and its rerun, scancel as a clean
// failure, and concurrent writers of one key.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pipeline/executor_slurm.h"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

const fs::path kClusterDir = GRANUDRAG_SLURM_CLUSTER_DIR;
const std::string kGranudrag = std::string(GRANUDRAG_BINARY_DIR) + "/granudrag";
const std::string kCiConfig = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";

struct TempDir {
  fs::path path;
  TempDir() {
    static std::atomic<int> n{0};
    path = fs::temp_directory_path() /
           ("granudrag-slurm-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

int count_of(const std::string& s, const std::string& part) {
  int n = 0;
  for (auto at = s.find(part); at != std::string::npos; at = s.find(part, at + part.size())) ++n;
  return n;
}

struct Result {
  int code;
  std::string output;
};

// Runs a shell command line, stdout and stderr together.
Result sh(const std::string& command) {
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

Result run_granudrag(const std::string& args) {
  return sh(kGranudrag + " " + args);
}

// `granudrag ARGS` in the background, its output in `log`.
pid_t granudrag_in_background(const std::string& args, const fs::path& log) {
  pid_t pid = ::fork();
  if (pid == 0) {
    std::string cmd = "exec " + kGranudrag + " " + args + " >" + log.string() + " 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid` at most `limit`; -1 if it is still running.
int wait_for_exit(pid_t pid, std::chrono::seconds limit) {
  auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : -2;
    std::this_thread::sleep_for(100ms);
  }
  return -1;
}

bool wait_until(const std::function<bool()>& condition, std::chrono::seconds limit) {
  auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(100ms);
  }
  return condition();
}

// Every artifact of a cache: "<stage>/<key>.h5" -> bytes.
std::map<std::string, std::string> artifacts(const fs::path& cache) {
  std::map<std::string, std::string> out;
  if (!fs::exists(cache)) return out;
  for (const auto& f : fs::recursive_directory_iterator(cache))
    if (f.path().extension() == ".h5")
      out[fs::relative(f.path(), cache).string()] = slurp(f.path());
  return out;
}

// An overlay of the ci profile: short drag runs, and `extra` YAML appended.
fs::path write_overlay(const fs::path& dir, const std::string& name, const std::string& drag,
                       const std::string& extra = "") {
  fs::path p = dir / (name + ".yaml");
  std::ofstream(p) << "extends: " << kCiConfig << "\n"
                   << "drag:\n"
                   << drag << extra;
  return p;
}

const std::string kShortDrag = "  max_time: 100.0\n  min_time: 50.0\n";

// Why the cluster is not there, or "" when it is.
std::string cluster_unavailable() {
  if (fs::exists(kClusterDir / "skip-reason")) return slurp(kClusterDir / "skip-reason");
  if (!fs::exists(kClusterDir / "ready"))
    return "no cluster in " + kClusterDir.string() +
           " (the ctest fixture slurm_cluster_start starts one: scripts/slurm-test-cluster.sh "
           "start " +
           kClusterDir.string() + ")";
  return "";
}

class Slurm : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = cluster_unavailable();
    if (!why.empty()) GTEST_SKIP() << "SLURM test cluster unavailable: " << why;
    ::setenv("SLURM_CONF", (kClusterDir / "slurm.conf").c_str(), 1);
    ::setenv("CI", "1", 1);  // plain progress lines
  }
  void TearDown() override {
    if (!fs::exists(kClusterDir / "ready")) return;
    // No job of this test may outlive its temporary cache.
    const std::string tag = pipeline_tag();
    Result q = sh("squeue --me -h -o '%i %j'");
    std::istringstream in(q.output);
    for (std::string id, name; in >> id >> name;)
      if (name.size() > tag.size() && name.compare(name.size() - tag.size(), tag.size(), tag) == 0)
        sh("scancel " + id);
  }
  std::string pipeline_tag() const { return "-" + granudrag::pipeline::slurm_cache_tag(cache); }
  std::string slurm_run(const fs::path& config, const std::string& target,
                        const std::string& more = "") const {
    return "run " + config.string() + " --target " + target + " --cache " + cache.string() +
           " --out " + (dir.path / "out").string() + " --executor slurm --poll-interval 0.3 " +
           more;
  }

  TempDir dir;
  fs::path cache = dir.path / "cache";
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_F(Slurm, SameArtifactsAsALocalRun) {
  fs::path config = write_overlay(dir.path, "tiny", kShortDrag,
                                  "experiments:\n  tiny:\n    target: drag\n    grid:\n"
                                  "      drag.force: [0.02, 0.05]\n");
  auto t0 = std::chrono::steady_clock::now();
  Result slurm = run_granudrag(slurm_run(config, "tiny"));
  const double slurm_s = seconds_since(t0);
  ASSERT_EQ(slurm.code, 0) << slurm.output;
  EXPECT_TRUE(contains(slurm.output, "5 task(s): 5 computed, 0 cached")) << slurm.output;
  // size on the submitting node; pack and equilibrate one job each; the two
  // drags, ready together, one array of two.
  EXPECT_EQ(count_of(slurm.output, "submitted as SLURM job"), 4) << slurm.output;
  EXPECT_TRUE(
      std::regex_search(slurm.output, std::regex("size: computed .* \\(on the submitting node, ")))
      << slurm.output;
  EXPECT_TRUE(std::regex_search(slurm.output,
                                std::regex("slurm: 2 drag tasks as array job [0-9]+ \\(gda-")))
      << slurm.output;
  EXPECT_TRUE(std::regex_search(slurm.output,
                                std::regex("drag\\[drag.force=0.05\\]: submitted as SLURM job "
                                           "[0-9]+_1 ")))
      << slurm.output;
  EXPECT_TRUE(contains(slurm.output, "slurm: 0 pending (0 in the queue), 0 running, 5 done"))
      << slurm.output;

  fs::path local_cache = dir.path / "local";
  t0 = std::chrono::steady_clock::now();
  Result local = run_granudrag("run " + config.string() + " --target tiny --cache " +
                               local_cache.string() + " --out " + (dir.path / "out").string());
  const double local_s = seconds_since(t0);
  ASSERT_EQ(local.code, 0) << local.output;

  auto a = artifacts(cache), b = artifacts(local_cache);
  ASSERT_EQ(a.size(), 5u);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    ASSERT_TRUE(b.count(name)) << name << " is in the slurm cache only";
    EXPECT_TRUE(bytes == b[name]) << name << " differs between the slurm and the local run";
  }
  std::printf("throughput: slurm %.1f s, local %.1f s for 5 tasks: %.0f vs %.0f tasks/min\n",
              slurm_s, local_s, 300.0 / slurm_s, 300.0 / local_s);

  Result again = run_granudrag(slurm_run(config, "tiny"));
  EXPECT_EQ(again.code, 0) << again.output;
  EXPECT_TRUE(contains(again.output, "0 computed, 5 cached")) << again.output;
  EXPECT_EQ(count_of(again.output, "submitted as SLURM job"), 0) << again.output;
}

// The whole ci profile (74 tasks: packings, drag runs, yield searches, the
// stress fit and every figure) through SLURM gives the same artifacts, key
// for key and byte for byte, as the local run the paper tier makes
// (paper.ci_profile, a fixture of this test too).
TEST_F(Slurm, CiProfileIsBitIdenticalToTheLocalRun) {
  const fs::path local_cache = fs::path(GRANUDRAG_BINARY_DIR) / "ci-profile" / "cache";
  const std::string ci = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";
  const auto t0 = std::chrono::steady_clock::now();
  Result r = run_granudrag("run " + ci + " --cache " + cache.string() + " --out " +
                           (dir.path / "out").string() +
                           " --executor slurm --max-jobs 2 --poll-interval 0.5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "74 task(s): 74 computed, 0 cached")) << r.output;
  std::printf("ci profile through SLURM (2 jobs at a time): %.1f s\n", seconds_since(t0));
  // The 74 tasks and the yield search's probes (drag and steady artifacts).
  const auto ours = artifacts(cache);
  ASSERT_GT(ours.size(), 43u);
  for (const auto& [name, bytes] : ours) {
    const fs::path theirs = local_cache / name;
    ASSERT_TRUE(fs::exists(theirs)) << name << " is not in the local ci-profile cache";
    EXPECT_TRUE(bytes == slurp(theirs)) << name << " differs between SLURM and the local run";
  }
}

TEST_F(Slurm, FailedJobIsReportedWithItsIdAndLogAndBlocksItsDependents) {
  // phi = 0.845 passes the checks made before anything runs (the packer's
  // limit is about 0.842) but the packing jams in the job, which only
  // running finds: the failure comes from the job itself.
  fs::path broken =
      write_overlay(dir.path, "broken", "  force: 0.05\n" + kShortDrag, "scene:\n  phi: 0.845\n");
  Result r = run_granudrag(slurm_run(broken, "steady"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex("pack: FAILED: SLURM job [0-9]+ FAILED, "
                                                     "exit code 1:0")))
      << r.output;
  EXPECT_TRUE(contains(r.output, "/slurm/pack-")) << r.output;  // the log it quotes
  EXPECT_TRUE(contains(r.output, "| granudrag run-task: pack: FAILED: dem: packing is jammed"))
      << r.output;
  EXPECT_TRUE(contains(r.output, "equilibrate: not run: pack did not complete")) << r.output;
  EXPECT_TRUE(contains(r.output, "1 computed, 0 cached, 1 failed, 3 skipped")) << r.output;
  EXPECT_FALSE(contains(r.output, "equilibrate: submitted")) << r.output;
  EXPECT_FALSE(fs::exists(cache / "pack") && !fs::is_empty(cache / "pack") &&
               fs::directory_iterator(cache / "pack")->path().extension() == ".h5");

  // After the fix (a larger overlap tolerance) only what is missing runs.
  fs::path fixed = write_overlay(dir.path, "fixed", "  force: 0.05\n" + kShortDrag,
                                 "scene:\n  phi: 0.845\npack:\n  max_overlap: 0.01\n");
  Result second = run_granudrag(slurm_run(fixed, "steady"));
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_TRUE(contains(second.output, "5 task(s): 4 computed, 1 cached")) << second.output;
  EXPECT_EQ(count_of(second.output, "submitted as SLURM job"), 3) << second.output;
  for (const char* stage : {"pack", "equilibrate", "drag"})
    EXPECT_TRUE(contains(second.output, std::string(stage) + ": submitted as SLURM job"))
        << second.output;
  EXPECT_TRUE(std::regex_search(second.output,
                                std::regex("steady: computed .* \\(on the submitting node, ")))
      << second.output;
  EXPECT_TRUE(contains(second.output, "size: cached")) << second.output;
}

TEST_F(Slurm, InterruptedSubmitterResumesWithoutComputingAnythingTwice) {
  // Four drags of a few seconds each on a two-CPU node: when all are
  // submitted, some are running and some still pending.
  fs::path config = write_overlay(dir.path, "resume", "  max_time: 400.0\n  min_time: 400.0\n",
                                  "experiments:\n  four:\n    target: drag\n    grid:\n"
                                  "      drag.force: [0.02, 0.03, 0.04, 0.05]\n");
  const fs::path first_log = dir.path / "first.log";
  pid_t submitter = granudrag_in_background(slurm_run(config, "four"), first_log);
  ASSERT_TRUE(
      wait_until([&] { return count_of(slurp(first_log), "]: submitted as SLURM job") == 4; }, 90s))
      << slurp(first_log);
  ::kill(submitter, SIGINT);  // as Ctrl-C would
  ASSERT_NE(wait_for_exit(submitter, 20s), -1);
  const std::string first = slurp(first_log);
  Result queue = sh("squeue --me -h -o '%j %T'");
  ASSERT_TRUE(contains(queue.output, pipeline_tag()))
      << "no job of the interrupted run is left in the queue:\n"
      << queue.output << first;

  Result second = run_granudrag(slurm_run(config, "four"));
  ASSERT_EQ(second.code, 0) << first << second.output;
  EXPECT_TRUE(contains(second.output, "already in the queue as SLURM job")) << second.output;
  EXPECT_TRUE(contains(second.output, "7 task(s):")) << second.output;
  // Every task was submitted exactly once over both runs, and every job log
  // says its job computed (none found the artifact already there).
  EXPECT_EQ(count_of(second.output, "submitted as SLURM job"), 0) << second.output;
  // size on the submitting node, the four drags as one array.
  EXPECT_EQ(count_of(first, "submitted as SLURM job"), 6) << first;
  EXPECT_EQ(count_of(first, "drag tasks as array job"), 1) << first;
  int logs = 0;
  for (const auto& f : fs::directory_iterator(cache / "slurm")) {
    if (f.path().extension() != ".log") continue;  // the array's key list
    const std::string log = slurp(f.path());
    EXPECT_EQ(count_of(log, ": computed "), 1) << f.path() << "\n" << log;
    EXPECT_FALSE(contains(log, "already cached")) << f.path() << "\n" << log;
    ++logs;
  }
  EXPECT_EQ(logs, 6);
  EXPECT_EQ(artifacts(cache).size(), 7u);
}

// Two submitters of one sweep on one cache at once (two users, or a
// resubmitted job of the submitter): both finish, each task's artifact is
// the one a local run writes, and the second adopts or finds what the first
// has, so no task is computed more than twice (both may submit a task that
// neither saw queued yet; the writes are temp-file-and-rename, no lock).
TEST_F(Slurm, TwoSubmittersOnOneCacheBothFinishWithTheLocalBytes) {
  fs::path config = write_overlay(dir.path, "two", kShortDrag,
                                  "experiments:\n  three:\n    target: steady\n    grid:\n"
                                  "      drag.force: [0.02, 0.03, 0.05]\n");
  const fs::path log_a = dir.path / "a.log", log_b = dir.path / "b.log";
  pid_t a = granudrag_in_background(slurm_run(config, "three"), log_a);
  ASSERT_TRUE(wait_until([&] { return contains(slurp(log_a), "submitted as SLURM job"); }, 60s))
      << slurp(log_a);
  pid_t b = granudrag_in_background(slurm_run(config, "three"), log_b);
  EXPECT_EQ(wait_for_exit(a, 180s), 0) << slurp(log_a);
  EXPECT_EQ(wait_for_exit(b, 180s), 0) << slurp(log_b);
  const std::string out_b = slurp(log_b);
  EXPECT_TRUE(contains(out_b, "already in the queue as SLURM job") || contains(out_b, ": cached"))
      << out_b;

  fs::path local_cache = dir.path / "local";
  Result local = run_granudrag("run " + config.string() + " --target three --cache " +
                               local_cache.string() + " --out " + (dir.path / "out").string());
  ASSERT_EQ(local.code, 0) << local.output;
  auto ours = artifacts(cache), theirs = artifacts(local_cache);
  EXPECT_EQ(ours.size(), theirs.size());
  for (const auto& [name, bytes] : theirs) {
    ASSERT_TRUE(ours.count(name)) << name << " is missing from the shared cache";
    EXPECT_TRUE(bytes == ours[name]) << name << " differs from the local run";
  }
  for (const auto& f : fs::recursive_directory_iterator(cache))
    EXPECT_FALSE(contains(f.path().filename().string(), ".tmp.")) << f.path();
}

TEST_F(Slurm, CancelledJobIsACleanFailure) {
  // A drag that would run for many minutes, cancelled once it runs.
  fs::path config = write_overlay(dir.path, "long", "  max_time: 100000.0\n  min_time: 100000.0\n");
  const fs::path log = dir.path / "submitter.log";
  auto t0 = std::chrono::steady_clock::now();
  pid_t submitter = granudrag_in_background(slurm_run(config, "steady"), log);
  std::smatch m;
  const std::regex submitted("drag: submitted as SLURM job ([0-9]+)");
  std::string text;
  ASSERT_TRUE(wait_until(
      [&] {
        text = slurp(log);
        return std::regex_search(text, m, submitted);
      },
      90s))
      << text;
  const std::string job = m[1];
  ASSERT_TRUE(wait_until(
      [&] { return contains(sh("squeue -h -j " + job + " -o %T").output, "RUNNING"); }, 60s));
  sh("scancel " + job);
  const int code = wait_for_exit(submitter, 60s);
  if (code == -1) ::kill(submitter, SIGKILL);
  ASSERT_EQ(code, 1) << "the submitter did not finish after scancel:\n" << slurp(log);
  text = slurp(log);
  EXPECT_TRUE(contains(text, "drag: FAILED: SLURM job " + job + " CANCELLED")) << text;
  EXPECT_TRUE(contains(text, "steady: not run: drag did not complete")) << text;
  EXPECT_LT(seconds_since(t0), 120.0);
}

// Two jobs computing one key at once (what two submitters of one sweep
// would do) both succeed, and the artifact is the one a local run writes:
// each writes its own temporary file and renames it into place, no lock.
// Needs no cluster: run-task is the job command.
TEST(SlurmJobCommand, ConcurrentWritersOfOneKeyLeaveOneIntactArtifact) {
  TempDir dir;
  const fs::path cache = dir.path / "cache", local = dir.path / "local";
  ASSERT_EQ(run_granudrag("run " + kCiConfig + " --target pack --cache " + cache.string()).code, 0);
  Result status =
      run_granudrag("status " + kCiConfig + " --target equilibrate --cache " + cache.string());
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(status.output, m, std::regex("missing\tequilibrate\t([0-9a-f]{16})")))
      << status.output;
  const std::string key = m[1];
  std::vector<pid_t> writers;
  for (int i = 0; i < 3; ++i)
    writers.push_back(granudrag_in_background("run-task " + kCiConfig +
                                                  " --target equilibrate --key " + key +
                                                  " --cache " + cache.string() + " --force",
                                              dir.path / ("writer" + std::to_string(i) + ".log")));
  for (std::size_t i = 0; i < writers.size(); ++i)
    EXPECT_EQ(wait_for_exit(writers[i], 120s), 0)
        << slurp(dir.path / ("writer" + std::to_string(i) + ".log"));

  ASSERT_EQ(
      run_granudrag("run " + kCiConfig + " --target equilibrate --cache " + local.string()).code,
      0);
  auto a = artifacts(cache), b = artifacts(local);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_TRUE(a == b) << "the concurrently written cache differs from a local run";
  for (const auto& f : fs::directory_iterator(cache / "equilibrate"))
    EXPECT_FALSE(contains(f.path().filename().string(), ".tmp.")) << f.path();
  Result show = run_granudrag("show " + key + " --cache " + cache.string());
  EXPECT_EQ(show.code, 0) << show.output;
  EXPECT_TRUE(contains(show.output, "intact")) << show.output;
}
