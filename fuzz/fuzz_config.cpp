// libFuzzer target: any bytes as a config file. The loader must answer with
// a Config or a ConfigError (file:line and why), never crash, hang or leak.
// `extends:` may name any path; the loader reads only regular files of at
// most 1 MiB, so the fuzzer cannot make it read a device forever.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/config.h"
#include "model/parameters.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const granudrag::io::Config c =
        granudrag::io::parse_config(text, "fuzz.yaml", granudrag::model::paper_schema());
    // Touch what a run would: every value's canonical text, every experiment
    // point checked as a config of its own.
    for (const auto& spec : c.schema().specs())
      (void)granudrag::io::canonical_text(c.value(spec.key));
    for (const auto& [name, e] : c.experiments())
      for (const auto& point : e.points()) {
        try {
          (void)c.with(point, name);
        } catch (const granudrag::io::ConfigError&) {
        }
      }
  } catch (const granudrag::io::ConfigError&) {
  }
  return 0;
}
