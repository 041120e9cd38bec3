// Writes seed artifacts for fuzz_artifact into the folder given: one with
// every dataset kind (float, int, bytes, scalars, groups, attributes), one
// empty, each in the current form and in the older form (the HDF5 file
// alone, without the 512-byte checksum block).
#include <cstdio>
#include <fstream>
#include <string>

#include "io/artifact_file.h"

namespace {

void write(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seed_artifacts DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  granudrag::io::ArtifactData full;
  full.put("state/x", {0.5, -1.25, 3.0, 4.5}, "d", "positions", {2, 2});
  full.put_int("state/kind", {0, 1, 2}, "1", "kinds");
  full.put_bytes("png", {0x89, 'P', 'N', 'G', 0, 1, 2, 3}, "bytes of a file");
  full.put_scalar("F_drag", 0.025, "k_n d", "drag force");
  full.put_scalar_int("steps", 1000, "1", "steps");
  full.set_attribute("granudrag_manifest", "{\"stage\":\"demo\"}");
  full.set_attribute("granudrag_summary", "{}");
  granudrag::io::ArtifactData empty;
  int n = 0;
  for (const auto* a : {&full, &empty}) {
    const auto bytes = granudrag::io::artifact_file_bytes(*a);
    write(dir + "/seed" + std::to_string(n) + ".h5", bytes);
    write(dir + "/seed" + std::to_string(n) + "-older.h5",
          std::vector<std::uint8_t>(bytes.begin() + 512, bytes.end()));
    ++n;
  }
  return 0;
}
