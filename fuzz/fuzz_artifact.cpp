// libFuzzer target: any bytes as an artifact file. The reader must refuse
// damaged bytes with an ArtifactFileError before HDF5 parses them (the
// checksum block), and an older file without the block is parsed first in a
// child process, so no input may crash, hang or leak the process.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/artifact_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  try {
    const granudrag::io::ArtifactData a = granudrag::io::parse_artifact_bytes(bytes, "fuzz.h5");
    (void)a.content_hash("granudrag_content_sha256");
  } catch (const granudrag::io::ArtifactFileError&) {
  }
  return 0;
}
