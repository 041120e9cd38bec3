// Inputs that once crashed, hung or were accepted wrongly, and the shapes of
// input the fuzzers (fuzz/, `make fuzz`) start from: each is replayed through
// the reader it attacks and must end in a clear refusal. A crash found by
// `make fuzz` is added to tests/io/fuzz_regressions/ (config/ or artifact/)
// before the reader is fixed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "io/artifact_file.h"
#include "io/config.h"
#include "model/parameters.h"

namespace fs = std::filesystem;

namespace {

const fs::path kInputs = fs::path(GRANUDRAG_SOURCE_DIR) / "tests" / "io" / "fuzz_regressions";

std::vector<fs::path> files(const std::string& kind) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kInputs / kind)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(FuzzRegressions, EveryConfigInputIsRefusedWithALocation) {
  const auto inputs = files("config");
  ASSERT_GE(inputs.size(), 8u);
  for (const auto& p : inputs) {
    // As a file (extends resolved beside it) and as text.
    for (bool as_file : {true, false}) {
      try {
        if (as_file)
          granudrag::io::load_config(p.string(), granudrag::model::paper_schema());
        else
          granudrag::io::parse_config(slurp(p), p.filename().string(),
                                      granudrag::model::paper_schema());
        ADD_FAILURE() << p << " was accepted";
      } catch (const granudrag::io::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos)
            << p << ": " << e.what();
      }
    }
  }
}

TEST(FuzzRegressions, EveryArtifactInputIsRefused) {
  const auto inputs = files("artifact");
  ASSERT_GE(inputs.size(), 3u);
  for (const auto& p : inputs) {
    const std::string b = slurp(p);
    const std::vector<std::uint8_t> bytes(b.begin(), b.end());
    EXPECT_THROW(granudrag::io::parse_artifact_bytes(bytes, p.filename().string()),
                 granudrag::io::ArtifactFileError)
        << p;
  }
}
