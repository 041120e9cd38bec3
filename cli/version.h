// What `granudrag --version` prints, as key -> value: version, git commit,
// whether the tree was dirty at build time, compiler, engine ISA. The same
// map goes into every .run.json sidecar (pipeline::Provenance::software).
#pragma once

#include <map>
#include <string>

namespace granudrag::cli {

std::map<std::string, std::string> software_info();

}  // namespace granudrag::cli
