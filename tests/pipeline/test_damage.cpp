// Damaged artifacts, swept: every single-bit flip of a real `size` artifact
// and 1000 random flips of a real `pack` artifact (the ci scene). Each
// damaged file must be refused before HDF5 parses it -- libhdf5 can crash
// on a flipped bit in its object headers, so "the process survived" is part
// of what is tested -- by `check` (status), `load` (which removes it) and the
// attribute reader (listings), and the next run must heal the cache: the
// recomputed file is byte-identical to the undamaged one. An artifact
// written before the checksum block existed is read, checked by its content
// hash and rewritten with a block.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>

#include "pipeline/runner.h"
#include "pipeline/store.h"
#include "test_support.h"

using namespace granudrag;
using granudrag::testing::TempDir;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

struct Sweep {
  std::size_t flips = 0, refused_by_check = 0, refused_by_load = 0, refused_by_attributes = 0;
};

// Flips bit `bit` of `original` into `path` and asks every reader.
void try_flip(pipeline::ArtifactStore& store, const std::string& stage, const std::string& key,
              const fs::path& path, const std::string& original, std::size_t bit, Sweep& s) {
  std::string damaged = original;
  damaged[bit / 8] = static_cast<char>(damaged[bit / 8] ^ (1 << (bit % 8)));
  ++s.flips;
  spit(path, damaged);
  if (store.check(stage, key) == pipeline::ArtifactState::Corrupt) ++s.refused_by_check;
  try {
    io::read_artifact_attributes(path.string());
  } catch (const io::ArtifactFileError&) {
    ++s.refused_by_attributes;
  }
  if (!store.load(stage, key)) ++s.refused_by_load;
  EXPECT_FALSE(fs::exists(path)) << "bit " << bit << ": a damaged file was kept";
}

}  // namespace

TEST(Damage, EveryBitFlipIsRefusedBeforeHdf5AndTheNextRunHeals) {
  TempDir dir;
  const io::Config cfg = granudrag::testing::ci_config();
  auto g = pipeline::TaskGraph::build(cfg, {"pack"});
  ASSERT_TRUE(granudrag::testing::run_quietly(g, dir.path, 1).ok());
  pipeline::ArtifactStore store(dir.path);
  const pipeline::Task* size = g.find_by_label("size");
  const pipeline::Task* pack = g.find_by_label("pack");
  ASSERT_TRUE(size && pack);
  const fs::path size_path = store.path_for("size", size->key);
  const fs::path pack_path = store.path_for("pack", pack->key);
  const std::string size_bytes = slurp(size_path), pack_bytes = slurp(pack_path);
  ASSERT_GT(size_bytes.size(), 512u);
  ASSERT_GT(pack_bytes.size(), 100000u);

  Sweep all;
  for (std::size_t bit = 0; bit < size_bytes.size() * 8; ++bit)
    try_flip(store, "size", size->key, size_path, size_bytes, bit, all);
  std::mt19937_64 rng(20261222);
  std::uniform_int_distribution<std::size_t> pick(0, pack_bytes.size() * 8 - 1);
  for (int k = 0; k < 1000; ++k)
    try_flip(store, "pack", pack->key, pack_path, pack_bytes, pick(rng), all);
  EXPECT_EQ(all.flips, size_bytes.size() * 8 + 1000);
  EXPECT_EQ(all.refused_by_check, all.flips);
  EXPECT_EQ(all.refused_by_attributes, all.flips);
  EXPECT_EQ(all.refused_by_load, all.flips);

  // Truncated at any length: refused too.
  for (std::size_t n : {std::size_t{0}, std::size_t{100}, std::size_t{512}, std::size_t{600},
                        pack_bytes.size() - 1}) {
    spit(pack_path, pack_bytes.substr(0, n));
    EXPECT_EQ(store.check("pack", pack->key), pipeline::ArtifactState::Corrupt) << n;
  }

  // The next run recomputes both, byte for byte.
  spit(size_path, size_bytes.substr(0, 700));
  const auto again = granudrag::testing::run_quietly(g, dir.path, 1);
  EXPECT_TRUE(again.ok());
  EXPECT_EQ(again.computed, 2);
  EXPECT_TRUE(slurp(size_path) == size_bytes);
  EXPECT_TRUE(slurp(pack_path) == pack_bytes);
}

namespace {

// A size artifact of the ci scene turned into an older form by `make_older`
// (given its path and current bytes) is valid, loads, and is rewritten to
// the current bytes.
void expect_older_form_is_rewritten(
    const std::function<void(const fs::path&, const std::string&)>& make_older) {
  TempDir dir;
  const io::Config cfg = granudrag::testing::ci_config();
  auto g = pipeline::TaskGraph::build(cfg, {"size"});
  ASSERT_TRUE(granudrag::testing::run_quietly(g, dir.path, 1).ok());
  pipeline::ArtifactStore store(dir.path);
  const pipeline::Task* size = g.find_by_label("size");
  const fs::path p = store.path_for("size", size->key);
  const std::string current = slurp(p);
  make_older(p, current);
  ASSERT_FALSE(slurp(p) == current);
  EXPECT_EQ(store.check("size", size->key), pipeline::ArtifactState::Valid);
  ASSERT_TRUE(store.load("size", size->key));
  EXPECT_TRUE(slurp(p) == current);
}

}  // namespace

TEST(Damage, AnArtifactWithoutTheChecksumBlockIsReadAndRewrittenWithOne) {
  // The older form: the HDF5 file alone (what follows the 512-byte block).
  expect_older_form_is_rewritten(
      [](const fs::path& p, const std::string& current) { spit(p, current.substr(512)); });
}

TEST(Damage, AnArtifactWithFixedLengthStringsIsReadAndRewrittenInTheCurrentForm) {
  // The older form: the same content with fixed-length string attributes.
  expect_older_form_is_rewritten([](const fs::path& p, const std::string&) {
    io::set_fixed_length_strings_for_testing(true);
    io::write_artifact_file(p.string(), io::read_artifact_file(p.string()));
    io::set_fixed_length_strings_for_testing(false);
  });
}

TEST(Damage, AFileThatIsNotAnArtifactIsRefusedWithItsReason) {
  TempDir dir;
  const fs::path p = dir.path / "x.h5";
  spit(p, std::string(2000, 'x'));
  try {
    io::read_artifact_file(p.string());
    FAIL() << "accepted";
  } catch (const io::ArtifactFileError& e) {
    EXPECT_NE(std::string(e.what()).find("not a granudrag artifact"), std::string::npos)
        << e.what();
  }
  try {
    io::read_artifact_file((dir.path / "missing.h5").string());
    FAIL() << "accepted";
  } catch (const io::ArtifactFileError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
}

// A disk that fills up while an artifact is written (the write(2) under the
// store fails with ENOSPC once 64 KiB are on it): the task fails with the
// system's reason, nothing partial is left, and the next run, with room,
// computes what failed.
TEST(Damage, AFullDiskFailsTheTaskWithTheSystemsReasonAndLeavesNothingPartial) {
  TempDir dir;
  const io::Config cfg = granudrag::testing::ci_config();
  auto g = pipeline::TaskGraph::build(cfg, {"pack"});
  std::size_t on_disk = 0;
  io::set_file_writer_for_testing([&](int fd, const void* data, std::size_t n) -> ssize_t {
    if (on_disk + n > 64 * 1024) {
      errno = ENOSPC;
      return -1;
    }
    const ssize_t w = ::write(fd, data, n);
    if (w > 0) on_disk += static_cast<std::size_t>(w);
    return w;
  });
  const auto full = granudrag::testing::run_quietly(g, dir.path, 1);
  io::set_file_writer_for_testing(nullptr);
  EXPECT_EQ(full.computed, 1);  // size (a few KiB)
  EXPECT_EQ(full.failed, 1);    // pack (hundreds of KiB)
  bool named = false;
  for (const auto& o : full.outcomes)
    if (o.kind == pipeline::TaskOutcome::Kind::Failed)
      named = named || o.message.find("No space left on device") != std::string::npos;
  EXPECT_TRUE(named);
  for (const auto& e : fs::recursive_directory_iterator(dir.path)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << e.path();
    if (e.path().parent_path().filename() == "pack") {
      EXPECT_NE(e.path().extension(), ".h5");
    }
  }
  const auto room = granudrag::testing::run_quietly(g, dir.path, 1);
  EXPECT_TRUE(room.ok());
  EXPECT_EQ(room.computed, 1);
  EXPECT_EQ(room.cached, 1);
}

// The same through the command on a real full file system: a 512 KiB tmpfs
// mounted in a private mount namespace (unshare -rm), where the machine
// allows one. Exit 1, the reason, the summary line, no partial file.
TEST(Damage, TheCommandOnAFullFileSystemExitsOneWithTheReasonAndItsSummary) {
  TempDir dir;
  const fs::path mnt = dir.path / "small";
  fs::create_directories(mnt);
  const std::string probe =
      "unshare -rm sh -c 'mount -t tmpfs -o size=512k tmpfs " + mnt.string() + "' 2>/dev/null";
  if (std::system(probe.c_str()) != 0)
    GTEST_SKIP() << "no private tmpfs here (unshare -rm mount); the injected full disk above "
                    "covers the store";
  const std::string cmd = "unshare -rm sh -c 'mount -t tmpfs -o size=512k tmpfs " + mnt.string() +
                          " && " + GRANUDRAG_BINARY_DIR + "/granudrag run " + GRANUDRAG_SOURCE_DIR +
                          "/configs/ci.yaml --target equilibrate --cache " + mnt.string() +
                          "/cache --out " + mnt.string() + "/out > " + (dir.path / "log").string() +
                          " 2>&1; echo $? > " + (dir.path / "rc").string() + "; ls -R " +
                          mnt.string() + " > " + (dir.path / "ls").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(slurp(dir.path / "rc"), "1\n") << slurp(dir.path / "log");
  const std::string log = slurp(dir.path / "log");
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_NE(log.find("granudrag: "), std::string::npos) << log;
  EXPECT_NE(log.find(" failed"), std::string::npos) << log;
  EXPECT_EQ(slurp(dir.path / "ls").find(".tmp."), std::string::npos) << slurp(dir.path / "ls");
}
