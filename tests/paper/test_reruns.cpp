// Per-stage reruns on the ci profile, as a user meets them with `make paper`:
//   - nothing changed: no stage runs;
//   - a figure-only key changed (a contour level): only that figure reruns;
//   - a force added to a sweep: only its drag run and what depends on it;
//   - `--force drag`: drag and everything below it, bit-identical again, on
//     another thread count;
//   - `granudrag status` names the key that made each stale task stale;
//   - a run killed mid-way resumes: finished artifacts are kept, none is
//     half-written, and only the missing work is done.
// Each test works on its own copy of the cache the paper.ci_profile test
// made, through the real `granudrag` executable.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

const fs::path kProfile = GRANUDRAG_CI_PROFILE_DIR;
const std::string kBinary = std::string(GRANUDRAG_BINARY_DIR) + "/granudrag";
const std::string kCiConfig = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";

struct Workspace {
  fs::path root, cache, out;
  Workspace() {
    static std::atomic<int> n{0};
    root = fs::temp_directory_path() /
           ("granudrag-rerun-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::remove_all(root);
    cache = root / "cache";
    out = root / "out";
    fs::create_directories(root);
    fs::copy(kProfile / "cache", cache, fs::copy_options::recursive);
  }
  ~Workspace() { fs::remove_all(root); }
  // A config that extends the ci profile with `overlay` (YAML).
  std::string config(const std::string& overlay) const {
    const fs::path p = root / "overlay.yaml";
    std::ofstream(p) << "extends: " << kCiConfig << "\n" << overlay;
    return p.string();
  }
};

struct Result {
  int code = -1;
  std::string output;
};

Result granudrag(const std::string& args) {
  const std::string cmd = kBinary + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  Result r;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Result run(const Workspace& w, const std::string& config, const std::string& extra = "") {
  return granudrag("run " + config + " --jobs 1 --cache " + w.cache.string() + " --out " +
                   w.out.string() + " " + extra);
}

// Labels of the tasks the run reports as `word` ("label: computed path (t s)",
// "label: cached  path").
std::set<std::string> labels(const std::string& output, const std::string& word) {
  std::set<std::string> out;
  const std::regex line("^(\\S+): " + word + " ");
  std::istringstream in(output);
  std::string s;
  std::smatch m;
  while (std::getline(in, s))
    if (std::regex_search(s, m, line)) out.insert(m[1].str());
  return out;
}
std::set<std::string> computed(const std::string& output) {
  return labels(output, "computed");
}
std::set<std::string> cached(const std::string& output) {
  return labels(output, "cached");
}

std::string show(const std::set<std::string>& s) {
  std::string out;
  for (const auto& x : s) out += "  " + x + "\n";
  return out.empty() ? "  (none)\n" : out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The artifact path a run line names for `label`.
fs::path artifact_of(const std::string& output, const std::string& label) {
  const std::regex line("^" + std::regex_replace(label, std::regex(R"([\[\]\.\+])"), R"(\$&)") +
                        R"(: (?:computed|cached)\s+(\S+\.h5))");
  std::istringstream in(output);
  std::string s;
  std::smatch m;
  while (std::getline(in, s))
    if (std::regex_search(s, m, line)) return m[1].str();
  return {};
}

const std::string kDragSingle = "drag[drag.force=0.05,scene.N_intruder=1]";
const std::string kSteadySingle = "steady[drag.force=0.05,scene.N_intruder=1]";

TEST(Reruns, NothingChangedRunsNoStage) {
  Workspace w;
  const auto t0 = std::chrono::steady_clock::now();
  Result r = run(w, kCiConfig);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(computed(r.output).empty()) << "computed although nothing changed:\n"
                                          << show(computed(r.output));
  EXPECT_NE(r.output.find(" 0 computed,"), std::string::npos) << r.output;
  EXPECT_GT(cached(r.output).size(), 30u) << r.output;
  RecordProperty("warm_rerun_seconds", std::to_string(seconds));
  std::cout << "warm rerun of the ci profile: " << seconds << " s\n";
  // The figures were exported again from the cache.
  for (const char* f : {"fig1", "fig2", "fig7", "figA1"})
    EXPECT_TRUE(fs::exists(w.out / (std::string(f) + ".png"))) << f;
}

TEST(Reruns, FigureOnlyKeyRerunsOnlyThatFigure) {
  Workspace w;
  const std::string cfg = w.config("fig7:\n  levels_xx: [4.0e-2, 2.0e-3]\n");
  Result status = granudrag("status " + cfg + " --cache " + w.cache.string());
  EXPECT_NE(status.output.find("key fig7.levels_xx changed"), std::string::npos) << status.output;
  Result r = run(w, cfg);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(computed(r.output), std::set<std::string>{"fig7"}) << show(computed(r.output));
  // The new figure differs from the reference run's.
  EXPECT_NE(slurp(w.out / "fig7.png"), slurp(kProfile / "out" / "fig7.png"));
}

TEST(Reruns, NewForceRunsOnlyItsDragAndWhatDependsOnIt) {
  Workspace w;
  const std::string cfg = w.config(
      "experiments:\n"
      "  fig2_delta:\n"
      "    target: steady\n"
      "    grid:\n"
      "      scene.Delta: [20.0]\n"
      "      drag.force: [0.02, 0.05, 0.03]\n");
  Result r = run(w, cfg);
  ASSERT_EQ(r.code, 0) << r.output;
  // figA1 draws the Delta = 20d two-intruder points beside the three-intruder
  // ones; figlift draws the lift of every two-intruder point, figvt the V(t)
  // of every point.
  const std::set<std::string> expected = {
      "drag[drag.force=0.03]", "steady[drag.force=0.03]", "fig2", "figA1", "figlift", "figvt"};
  EXPECT_EQ(computed(r.output), expected) << "computed:\n" << show(computed(r.output));
}

TEST(Reruns, ForceDragRecomputesDragAndBelowBitIdenticalOnTwoThreads) {
  Workspace w;
  Result before = run(w, kCiConfig, "--target fig2_single");
  ASSERT_EQ(before.code, 0) << before.output;
  const fs::path drag_path = artifact_of(before.output, kDragSingle);
  const fs::path steady_path = artifact_of(before.output, kSteadySingle);
  ASSERT_FALSE(drag_path.empty()) << before.output;
  const std::string drag_bytes = slurp(drag_path), steady_bytes = slurp(steady_path);

  Result r = run(w, kCiConfig, "--target fig2_single --force drag --threads 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(computed(r.output), (std::set<std::string>{kDragSingle, kSteadySingle}))
      << show(computed(r.output));
  const std::set<std::string> upstream = cached(r.output);
  for (const char* s :
       {"size[scene.N_intruder=1]", "pack[scene.N_intruder=1]", "equilibrate[scene.N_intruder=1]"})
    EXPECT_TRUE(upstream.count(s)) << s << " should stay cached:\n" << r.output;
  // Same config and seed, two threads instead of one: the same bytes.
  EXPECT_TRUE(slurp(drag_path) == drag_bytes) << "drag artifact changed on recompute";
  EXPECT_TRUE(slurp(steady_path) == steady_bytes) << "steady artifact changed on recompute";
}

TEST(Reruns, StatusSaysWhyEachStaleTaskIsStale) {
  Workspace w;
  // The drag stop rule reads drag.target_rel_error; nothing upstream of drag does.
  const std::string cfg = w.config("drag:\n  target_rel_error: 0.05\n");
  Result s = granudrag("status " + cfg + " --cache " + w.cache.string());
  ASSERT_EQ(s.code, 0) << s.output;
  std::istringstream in(s.output);
  std::string line, task;
  std::map<std::string, std::vector<std::string>> reasons;  // stale task -> its reasons
  std::set<std::string> still_cached;
  while (std::getline(in, line)) {
    if (line.rfind("stale\t", 0) == 0) {
      task = line.substr(6, line.find('\t', 6) - 6);
      reasons[task];
    } else if (line.rfind("\t- ", 0) == 0 && !task.empty()) {
      reasons[task].push_back(line.substr(3));
    } else {
      task.clear();
      if (line.rfind("cached\t", 0) == 0)
        still_cached.insert(line.substr(7, line.find('\t', 7) - 7));
    }
  }
  int drags = 0, steadies = 0;
  for (const auto& [t, why] : reasons) {
    std::string all;
    for (const auto& r : why) all += r + "; ";
    if (t.rfind("drag[", 0) == 0) {
      ++drags;
      EXPECT_NE(all.find("key drag.target_rel_error changed 0.1 -> 0.05"), std::string::npos)
          << t << ": " << all;
    } else if (t.rfind("steady[", 0) == 0) {
      ++steadies;
      EXPECT_NE(all.find("upstream drag changed"), std::string::npos) << t << ": " << all;
    }
    EXPECT_FALSE(why.empty()) << t << " is stale without a reason";
  }
  EXPECT_GE(drags, 5) << s.output;
  EXPECT_GE(steadies, 5) << s.output;
  for (const char* t : {"size", "pack", "equilibrate", "pack[scene.Delta=15.0]"})
    EXPECT_TRUE(still_cached.count(t)) << t << " does not read the key and must stay cached\n"
                                       << s.output;
}

TEST(Reruns, KilledRunResumesWithoutLosingOrHalfWritingArtifacts) {
  Workspace w;
  // Forget the two fig2_delta drag runs (and their steady results).
  Result first = run(w, kCiConfig, "--target fig2_delta");
  ASSERT_EQ(first.code, 0) << first.output;
  const std::string a = "drag[drag.force=0.02]", b = "drag[drag.force=0.05]";
  const fs::path path_a = artifact_of(first.output, a), path_b = artifact_of(first.output, b);
  ASSERT_FALSE(path_a.empty() || path_b.empty()) << first.output;
  const std::string bytes_a = slurp(path_a);
  for (const auto& p : {path_a, path_b}) fs::remove(p);

  // Start the run, wait for the first drag to land, kill it while the second computes.
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (w.root / "killed.log").string();
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    ::execl(kBinary.c_str(), kBinary.c_str(), "run", kCiConfig.c_str(), "--target", "fig2_delta",
            "--jobs", "1", "--cache", w.cache.string().c_str(), "--out", w.out.string().c_str(),
            static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  bool one_landed = false;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(path_a) || fs::exists(path_b)) {
      one_landed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_TRUE(one_landed) << slurp(w.root / "killed.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const bool killed = WIFSIGNALED(status);
  const bool a_done = fs::exists(path_a), b_done = fs::exists(path_b);
  ASSERT_TRUE(killed && !(a_done && b_done))
      << "the run finished before it could be killed; nothing to resume:\n"
      << slurp(w.root / "killed.log");

  // Nothing half-written: every artifact in the cache verifies.
  Result s = granudrag("status " + kCiConfig + " --cache " + w.cache.string());
  EXPECT_NE(s.output.find(" 0 corrupt"), std::string::npos) << s.output;

  // The rerun keeps the finished drag and computes only the other.
  Result r = run(w, kCiConfig, "--target fig2_delta");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string done = a_done ? a : b, missing = a_done ? b : a;
  const std::set<std::string> c = computed(r.output);
  EXPECT_TRUE(cached(r.output).count(done)) << r.output;
  EXPECT_TRUE(c.count(missing)) << r.output;
  EXPECT_FALSE(c.count(done)) << r.output;
  EXPECT_EQ(slurp(path_a), bytes_a) << "the resumed run is not bit-identical to the first";
  // The killed writer's temporary file is gone once the task has been written again.
  for (const auto& e : fs::directory_iterator(w.cache / "drag"))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos)
        << "left-over temporary " << e.path();
}

}  // namespace
