#include "cli/commands.h"
#include "io/config.h"

namespace granudrag::cli {

std::string did_you_mean(const std::string& word, const std::vector<std::string>& choices) {
  return io::nearest_word(word, choices);
}

}  // namespace granudrag::cli
