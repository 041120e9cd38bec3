// The artifact store: atomic writes, damage detection, concurrent requests.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <iterator>

#include "pipeline/runner.h"
#include "pipeline/store.h"
#include "test_support.h"

using namespace granudrag;
using granudrag::testing::CountingStage;
using granudrag::testing::TempDir;
namespace fs = std::filesystem;

namespace {

pipeline::Manifest manifest_for(double phi) {
  pipeline::Manifest m;
  m.stage = "demo";
  m.version = 1;
  m.params["scene.phi"] = phi;
  return m;
}

io::ArtifactData payload(double v) {
  io::ArtifactData d;
  d.put_scalar("value", v, "1", "a value");
  d.put("bulk", std::vector<double>(5000, v), "1", "bulk data");
  return d;
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::exists(dir))
    for (const auto& f : fs::directory_iterator(dir)) out.push_back(f.path());
  return out;
}

void flip_byte(const fs::path& p, std::size_t offset) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c;
  f.get(c);
  f.seekp(static_cast<std::streamoff>(offset));
  f.put(static_cast<char>(c ^ 0x5a));
}

pipeline::RunSummary run(pipeline::TaskGraph& g, const fs::path& cache, int jobs = 1,
                         std::set<std::string> force = {}) {
  return granudrag::testing::run_quietly(g, cache, jobs, std::move(force));
}

}  // namespace

TEST(Store, SaveLoadRoundTripAndNoTemporaryFilesLeft) {
  TempDir dir;
  pipeline::ArtifactStore store(dir.path);
  auto m = manifest_for(0.8);
  fs::path p = store.save(m, "demo", payload(3.5), {});
  EXPECT_EQ(p, dir.path / "demo" / (m.key() + ".h5"));
  auto loaded = store.load("demo", m.key());
  ASSERT_TRUE(loaded);
  EXPECT_EQ(loaded->scalar("value"), 3.5);
  EXPECT_EQ(loaded->attribute(pipeline::kAttrKey), m.key());
  EXPECT_EQ(pipeline::Manifest::parse(loaded->attribute(pipeline::kAttrManifest)).key(), m.key());
  for (const auto& f : files_in(dir.path / "demo"))
    EXPECT_EQ(f.string().find(".tmp."), std::string::npos) << f;
  EXPECT_EQ(store.check("demo", m.key()), pipeline::ArtifactState::Valid);
  auto prov = store.provenance("demo", m.key());
  ASSERT_TRUE(prov);
}

TEST(Store, AnInterruptedWriteLeavesNoArtifact) {
  TempDir dir;
  pipeline::ArtifactStore store(dir.path);
  auto m = manifest_for(0.8);
  // What a killed writer leaves: a partial temporary file beside the target.
  fs::create_directories(dir.path / "demo");
  std::ofstream(dir.path / "demo" / (m.key() + ".h5.tmp.999.1.0")) << "\x89HDF\r\n partial";
  EXPECT_EQ(store.check("demo", m.key()), pipeline::ArtifactState::Missing);
  EXPECT_FALSE(store.load("demo", m.key()));
  // Writing the task again clears what a dead writer of this host left, and
  // only that: not a live process's temporary, not another key's, not another
  // host's (a job on a shared cache holds no lock this host could see).
  char buf[256] = {0};
  ::gethostname(buf, sizeof buf - 1);
  std::string host(buf);
  for (char& c : host)
    if (c == '.' || c == '/') c = '_';
  const pid_t dead = ::fork();
  if (dead == 0) std::_Exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string d = std::to_string(dead), live = std::to_string(::getppid());
  const fs::path of_dead = dir.path / "demo" / (m.key() + ".h5.tmp." + host + "." + d + ".1.0");
  const fs::path of_live = dir.path / "demo" / (m.key() + ".h5.tmp." + host + "." + live + ".1.0");
  const fs::path elsewhere = dir.path / "demo" / (m.key() + ".h5.tmp.otherhost." + d + ".1.0");
  auto other = manifest_for(0.7);
  const fs::path other_key =
      dir.path / "demo" / (other.key() + ".h5.tmp." + host + "." + d + ".1.0");
  for (const auto& p : {of_dead, of_live, elsewhere, other_key}) std::ofstream(p) << "partial";
  store.save(m, "demo", payload(1.0), {});
  EXPECT_FALSE(fs::exists(of_dead));
  EXPECT_TRUE(fs::exists(of_live));
  EXPECT_TRUE(fs::exists(elsewhere));
  EXPECT_TRUE(fs::exists(other_key));
  EXPECT_TRUE(store.load("demo", m.key()));
}

TEST(Store, DamagedArtifactsAreDetectedRemovedAndNeverRead) {
  TempDir dir;
  pipeline::ArtifactStore store(dir.path);
  auto m = manifest_for(0.8);
  fs::path p = store.save(m, "demo", payload(2.0), {});
  const auto size = fs::file_size(p);

  // A flipped byte inside the bulk data: HDF5 opens it, the hash does not match.
  flip_byte(p, size - 8000);
  std::string why;
  EXPECT_EQ(store.check("demo", m.key(), &why), pipeline::ArtifactState::Corrupt);
  EXPECT_NE(why.find("SHA-256"), std::string::npos) << why;
  std::string warning;
  EXPECT_FALSE(store.load("demo", m.key(), [&](const std::string& w) { warning = w; }));
  EXPECT_NE(warning.find("damaged"), std::string::npos);
  EXPECT_FALSE(fs::exists(p));

  // A truncated file: HDF5 cannot open it.
  p = store.save(m, "demo", payload(2.0), {});
  fs::resize_file(p, size / 2);
  EXPECT_EQ(store.check("demo", m.key(), &why), pipeline::ArtifactState::Corrupt);
  EXPECT_FALSE(store.load("demo", m.key()));
  EXPECT_FALSE(fs::exists(p));
}

TEST(Store, RunnerRecomputesADamagedArtifact) {
  TempDir dir;
  CountingStage stage("demo", {}, {"scene.phi"});
  io::Config c(model::paper_schema());
  pipeline::TaskGraph g([](const std::string&) { return nullptr; });
  auto& t = g.add(stage, c);
  EXPECT_EQ(run(g, dir.path).computed, 1);
  fs::path p = dir.path / "demo" / (t.key + ".h5");
  flip_byte(p, fs::file_size(p) - 4000);
  auto s = run(g, dir.path);
  EXPECT_EQ(s.computed, 1);
  EXPECT_EQ(stage.runs, 2);
  pipeline::ArtifactStore store(dir.path);
  EXPECT_EQ(store.check("demo", t.key), pipeline::ArtifactState::Valid);
}

TEST(Store, TwoThreadsAskingForOneArtifactComputeItOnce) {
  TempDir dir;
  CountingStage stage("demo", {}, {"scene.phi"});
  stage.sleep_ms = 300;
  io::Config c(model::paper_schema());
  pipeline::TaskGraph g1([](const std::string&) { return nullptr; });
  pipeline::TaskGraph g2([](const std::string&) { return nullptr; });
  g1.add(stage, c);
  g2.add(stage, c);
  pipeline::RunSummary s1, s2;
  std::thread a([&] { s1 = run(g1, dir.path); });
  std::thread b([&] { s2 = run(g2, dir.path); });
  a.join();
  b.join();
  EXPECT_EQ(stage.runs, 1);
  EXPECT_EQ(s1.computed + s2.computed, 1);
  EXPECT_EQ(s1.cached + s2.cached, 1);
}

TEST(Store, TwoProcessesAskingForOneArtifactComputeItOnce) {
  TempDir dir;
  const fs::path counter = dir.path / "computations.log";
  auto child = [&]() {
    // Each process counts its real computations in a shared append-only file.
    struct AppendingStage : CountingStage {
      fs::path log;
      AppendingStage(fs::path l) : CountingStage("demo", {}, {"scene.phi"}), log(std::move(l)) {
        sleep_ms = 400;
      }
      pipeline::StageResult run(const pipeline::StageContext& ctx) const override {
        std::ofstream(log, std::ios::app) << ::getpid() << "\n";
        return CountingStage::run(ctx);
      }
    } stage(counter);
    io::Config c(model::paper_schema());
    pipeline::TaskGraph g([](const std::string&) { return nullptr; });
    g.add(stage, c);
    auto s = run(g, dir.path);
    return s.ok() ? 0 : 1;
  };
  pid_t pids[2];
  for (pid_t& pid : pids) {
    pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) ::_exit(child());
  }
  for (pid_t pid : pids) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  std::ifstream in(counter);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 1);
  pipeline::ArtifactStore store(dir.path);
  io::Config c(model::paper_schema());
  CountingStage probe("demo", {}, {"scene.phi"});
  pipeline::TaskGraph g([](const std::string&) { return nullptr; });
  auto& t = g.add(probe, c);
  EXPECT_EQ(store.check("demo", t.key), pipeline::ArtifactState::Valid);
}
