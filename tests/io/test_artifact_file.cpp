// HDF5 artifact files: round trip, byte stability, content hash sensitivity.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/artifact_file.h"

using namespace granudrag::io;

namespace {
std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
ArtifactData sample() {
  ArtifactData d;
  d.put("state/x", {1.0, 2.5, -3.25, 1e-300}, "d", "positions");
  d.put("field", {1, 2, 3, 4, 5, 6}, "k_n/d", "a 2x3 field", {2, 3});
  d.put_int("state/species", {0, 1, 1, 0}, "1", "species");
  d.put_scalar("L", 62.6577687067901, "d", "box");
  d.put_scalar_int("N", 4000, "1", "count");
  d.set_attribute("note", "hello");
  return d;
}
}  // namespace

TEST(ArtifactFile, RoundTripKeepsEveryValueShapeAndUnit) {
  auto dir = std::filesystem::temp_directory_path();
  std::string p = (dir / ("gd-art-" + std::to_string(::getpid()) + ".h5")).string();
  ArtifactData d = sample();
  write_artifact_file(p, d);
  ArtifactData r = read_artifact_file(p);
  EXPECT_EQ(r.f64("state/x"), d.f64("state/x"));
  EXPECT_EQ(r.i64("state/species"), d.i64("state/species"));
  EXPECT_EQ(r.dataset("field").shape, (std::vector<std::uint64_t>{2, 3}));
  EXPECT_EQ(r.dataset("field").unit, "k_n/d");
  EXPECT_EQ(r.scalar("L"), 62.6577687067901);
  EXPECT_EQ(r.scalar_int("N"), 4000);
  EXPECT_TRUE(r.dataset("L").shape.empty());
  EXPECT_EQ(r.attribute("note"), "hello");
  EXPECT_EQ(r.content_hash(""), d.content_hash(""));
  std::filesystem::remove(p);
}

TEST(ArtifactFile, EqualContentGivesEqualBytes) {
  auto dir = std::filesystem::temp_directory_path();
  std::string a = (dir / ("gd-a-" + std::to_string(::getpid()) + ".h5")).string();
  std::string b = (dir / ("gd-b-" + std::to_string(::getpid()) + ".h5")).string();
  write_artifact_file(a, sample());
  write_artifact_file(b, sample());
  EXPECT_EQ(slurp(a), slurp(b));
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST(ArtifactFile, ContentHashSeesEveryBit) {
  ArtifactData d = sample();
  std::string h = d.content_hash("");
  ArtifactData e = sample();
  auto x = e.f64("state/x");
  x[3] = std::nextafter(x[3], 1.0);  // one ulp
  e.put("state/x", x, "d", "positions");
  EXPECT_NE(e.content_hash(""), h);
  ArtifactData f = sample();
  f.set_attribute("note", "hellp");
  EXPECT_NE(f.content_hash(""), h);
  EXPECT_EQ(f.content_hash("note"), d.content_hash("note"));
}

TEST(ArtifactFile, GarbageIsReportedNotRead) {
  auto dir = std::filesystem::temp_directory_path();
  std::string p = (dir / ("gd-garbage-" + std::to_string(::getpid()) + ".h5")).string();
  std::ofstream(p) << "this is not HDF5";
  EXPECT_THROW(read_artifact_file(p), ArtifactFileError);
  std::filesystem::remove(p);
}

TEST(ArtifactFile, ByteArraysRoundTripAndEnterTheHash) {
  auto dir = std::filesystem::temp_directory_path();
  std::string p = (dir / ("gd-bytes-" + std::to_string(::getpid()) + ".h5")).string();
  ArtifactData d = sample();
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', 0, 255, 7};
  d.put_bytes("figure/png", png, "a PNG");
  write_artifact_file(p, d);
  ArtifactData r = read_artifact_file(p);
  EXPECT_EQ(r.bytes("figure/png"), png);
  EXPECT_EQ(r.content_hash(""), d.content_hash(""));
  png[5] = 254;
  d.put_bytes("figure/png", png, "a PNG");
  EXPECT_NE(r.content_hash(""), d.content_hash(""));
  std::filesystem::remove(p);
}

// The netCDF-4 conventions xarray's h5netcdf engine reads: dimension names
// survive the round trip and enter the content hash; a coordinate that does
// not match its axis is refused when writing.
TEST(ArtifactFile, DimensionNamesRoundTripAsDimensionScales) {
  auto dir = std::filesystem::temp_directory_path();
  std::string p = (dir / ("gd-dims-" + std::to_string(::getpid()) + ".h5")).string();
  ArtifactData d = sample();
  d.put("grid/x", {0.0, 1.0, 2.0}, "d", "x");
  d.put("grid/y", {-1.0, 1.0}, "d", "y");
  d.put("grid/f", {1, 2, 3, 4, 5, 6}, "k_n", "f [y, x]", {2, 3});
  d.set_dims("grid/x", {"x"});
  d.set_dims("grid/y", {"y"});
  const std::string without = d.content_hash("");
  d.set_dims("grid/f", {"y", "x"});
  EXPECT_NE(d.content_hash(""), without);
  write_artifact_file(p, d);
  bool current = false;
  ArtifactData r = read_artifact_file(p, &current);
  EXPECT_TRUE(current);
  EXPECT_EQ(r.dataset("grid/f").dims, (std::vector<std::string>{"y", "x"}));
  EXPECT_EQ(r.dataset("grid/x").dims, (std::vector<std::string>{"x"}));
  EXPECT_TRUE(r.dataset("state/x").dims.empty());
  EXPECT_EQ(r.content_hash(""), d.content_hash(""));
  EXPECT_EQ(artifact_file_bytes(r), artifact_file_bytes(d));
  EXPECT_EQ(coordinate_name("grid/f", "x"), "grid/x");
  EXPECT_EQ(coordinate_name("f", "x"), "x");

  ArtifactData bad = d;
  bad.put("grid/g", {1, 2, 3, 4, 5, 6}, "k_n", "g", {3, 2});
  bad.set_dims("grid/g", {"y", "x"});  // axis 0 has 3 values, y has 2
  EXPECT_THROW(artifact_file_bytes(bad), ArtifactFileError);
  EXPECT_THROW(bad.set_dims("grid/g", {"y"}), std::invalid_argument);
  std::filesystem::remove(p);
}

TEST(ArtifactFile, FixedLengthStringsOfOlderFilesAreReadAsNotCurrent) {
  auto dir = std::filesystem::temp_directory_path();
  std::string p = (dir / ("gd-fixed-" + std::to_string(::getpid()) + ".h5")).string();
  ArtifactData d = sample();
  d.set_attribute("empty", "");
  d.set_attribute("text", "\u03c3_xx in k_n");  // UTF-8
  set_fixed_length_strings_for_testing(true);
  write_artifact_file(p, d);
  set_fixed_length_strings_for_testing(false);
  bool current = true;
  ArtifactData r = read_artifact_file(p, &current);
  EXPECT_FALSE(current);
  EXPECT_EQ(r.attribute("text"), "\u03c3_xx in k_n");
  EXPECT_EQ(r.attribute("empty"), "");
  EXPECT_EQ(r.content_hash(""), d.content_hash(""));
  const std::vector<std::uint8_t> now = artifact_file_bytes(d);
  EXPECT_NE(slurp(p), std::string(now.begin(), now.end()));
  write_artifact_file(p, r);
  read_artifact_file(p, &current);
  EXPECT_TRUE(current);
  std::filesystem::remove(p);
}
