#include "cli/version.h"

#include <ostream>

#include "cli/commands.h"
#include "cli/version_info.h"
#include "dem/params.h"

namespace granudrag::cli {

std::map<std::string, std::string> software_info() {
  return {{"version", GRANUDRAG_VERSION},
          {"git_commit", GRANUDRAG_GIT_COMMIT},
          {"git_dirty", GRANUDRAG_GIT_DIRTY ? "true" : "false"},
          {"compiler", std::string("GCC ") + __VERSION__},
          {"engine_isa", dem::engine_isa()}};
}

int cmd_version(std::ostream& out) {
  const auto info = software_info();
  out << "granudrag " << info.at("version") << "\n";
  for (const char* k : {"git_commit", "git_dirty", "compiler", "engine_isa"})
    out << "  " << k << ": " << info.at(k) << "\n";
  return kExitOk;
}

}  // namespace granudrag::cli
