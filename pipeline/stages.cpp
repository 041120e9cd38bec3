// The registry of stages, in data-flow order.
#include "pipeline/stage.h"
#include "pipeline/stages/stages.h"

#include <stdexcept>

namespace granudrag::pipeline {

static std::vector<const Stage*>& registry() {
  static std::vector<const Stage*> stages = {&stages::size_stage(), &stages::pack_stage(),
                                                     &stages::equilibrate_stage(),
                                                     &stages::drag_stage(),
                                                     &stages::steady_stage(),
                                                     &stages::contacts_stage(),
                                                     &stages::frames_stage(),
                                                     &stages::yield_stage(),
                                                     &stages::stress_stage(),
                                                     &stages::fit_stage()};
  return stages;
}

const std::vector<const Stage*>& all_stages() { return registry(); }

void register_stage(const Stage* stage) {
  if (find_stage(stage->name())) {
    if (find_stage(stage->name()) == stage) return;
    throw std::logic_error("two stages are named " + stage->name());
  }
  registry().push_back(stage);
}

const Stage* find_stage(const std::string& name) {
  for (const Stage* s : all_stages())
    if (s->name() == name) return s;
  return nullptr;
}

}  // namespace granudrag::pipeline
