// The compute cost behind a reported number (report.h, compute_cost): every
// distinct task a number rests on, once, with the wall time and threads of
// its sidecar; a search's own time is never added to its probes'.
#include <set>

#include "pipeline/report.h"
#include "pipeline/report_detail.h"

namespace granudrag::pipeline {

namespace {

using namespace report_detail;

// ---- compute cost --------------------------------------------------------------

class CostWalker {
 public:
  explicit CostWalker(ArtifactStore& store) : store_(store) {}

  void visit(const Task* t) {
    if (!seen_.insert(t->stage->name() + "/" + t->key).second) return;
    for (const auto& [name, up] : t->inputs) visit(up);
    if (const auto* search = dynamic_cast<const SearchStage*>(t->stage)) {
      for (const Task* probe : replay(*search, *t)) visit(probe);
      return;  // its sidecar time already includes the probes it ran
    }
    if (auto prov = store_.provenance(t->stage->name(), t->key)) {
      cost_.wall_seconds += prov->wall_seconds;
      cost_.threads.insert(prov->threads);
      ++cost_.tasks;
    } else if (std::filesystem::exists(store_.path_for(t->stage->name(), t->key))) {
      ++cost_.unrecorded;
    }
  }

  const ComputeCost& cost() const { return cost_; }

 private:
  // The probes of a search, found as the runner finds them: ask next_probe
  // with the probes so far, as long as each asked-for probe is cached.
  std::vector<const Task*> replay(const SearchStage& search, const Task& t) {
    std::vector<const Task*> out;
    const Stage* probe_stage = find_stage(search.probe_stage());
    if (!probe_stage) return out;
    std::map<std::string, const io::ArtifactData*> inputs;
    for (const auto& [name, up] : t.inputs) {
      const io::ArtifactData* d = load(up->stage->name(), up->key);
      if (!d) return out;
      inputs[name] = d;
    }
    NullProgress progress;
    StageContext ctx(search, t.config, inputs, progress, 1);
    ctx.set_input_names(t.input_order);
    std::vector<Probe> probes;
    while (auto next = search.next_probe(ctx)) {
      const Task& probe = probe_graph_.add(*probe_stage, t.config.with(*next, t.label + " probe"));
      const io::ArtifactData* d = load(probe_stage->name(), probe.key);
      if (!d) break;
      out.push_back(&probe);
      probes.push_back(Probe{*next, probe.key, d});
      ctx.set_probes(probes);
    }
    return out;
  }

  const io::ArtifactData* load(const std::string& stage, const std::string& key) {
    auto [it, fresh] = data_.try_emplace(stage + "/" + key);
    if (fresh) it->second = store_.load(stage, key);
    return it->second ? &*it->second : nullptr;
  }

  ArtifactStore& store_;
  TaskGraph probe_graph_;
  std::set<std::string> seen_;
  std::map<std::string, std::optional<io::ArtifactData>> data_;
  ComputeCost cost_;
};

}  // namespace

ComputeCost compute_cost(const std::vector<const Task*>& roots, ArtifactStore& store) {
  CostWalker walker(store);
  for (const Task* t : roots) walker.visit(t);
  return walker.cost();
}

}  // namespace granudrag::pipeline
