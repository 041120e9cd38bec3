#include "pipeline/graph.h"

#include <algorithm>
#include <set>

namespace granudrag::pipeline {

Manifest make_manifest(const Stage& stage, const io::Config& config,
                       const std::map<std::string, Task*>& inputs) {
  Manifest m;
  m.stage = stage.name();
  m.version = stage.version();
  for (const auto& k : stage.keys()) {
    if (io::enters_manifest(config.schema().find(k), config.value(k)))
      m.params[k] = config.value(k);
  }
  for (const auto& [name, t] : inputs) m.upstream[name] = t->key;
  // A search's probes are found while it runs, so their keys cannot enter
  // its manifest; the versions of the probe stage and of everything upstream
  // of it do, so that a change to how a probe is computed reruns the search.
  if (const auto* search = dynamic_cast<const SearchStage*>(&stage)) {
    std::set<std::string> versions;
    std::vector<std::string> todo = {search->probe_stage()};
    std::set<std::string> seen;
    while (!todo.empty()) {
      const std::string name = todo.back();
      todo.pop_back();
      if (!seen.insert(name).second) continue;
      const Stage* s = find_stage(name);
      if (!s) continue;
      versions.insert(name + ":" + std::to_string(s->version()));
      for (const auto& up : s->upstream()) todo.push_back(up);
    }
    std::string joined;
    for (const auto& v : versions) joined += (joined.empty() ? "" : ",") + v;
    m.upstream["probe_stage_versions"] = joined;
  }
  return m;
}

std::string TaskGraph::label_for(const Stage& stage, const io::Config& config) const {
  if (!has_base_) return stage.name();
  // Keys read by this stage or anything upstream of it.
  std::set<std::string> relevant;
  std::vector<const Stage*> todo = {&stage};
  std::set<const Stage*> seen;
  while (!todo.empty()) {
    const Stage* s = todo.back();
    todo.pop_back();
    if (!seen.insert(s).second) continue;
    for (const auto& k : s->keys()) relevant.insert(k);
    for (const auto& in : s->inputs(config)) {
      if (const Stage* u = resolver_(in.stage)) todo.push_back(u);
      // Keys an input overrides are fixed by this stage, not by the point.
    }
  }
  std::string suffix;
  for (const auto& k : relevant) {
    const std::string now = io::canonical_text(config.value(k));
    if (now == io::canonical_text(base_.value(k))) continue;
    suffix += (suffix.empty() ? "" : ",") + k + "=" + now;
  }
  return suffix.empty() ? stage.name() : stage.name() + "[" + suffix + "]";
}

Task& TaskGraph::add(const Stage& stage, const io::Config& config) {
  std::map<std::string, Task*> inputs;
  std::vector<std::string> order;
  for (const auto& in : stage.inputs(config)) {
    order.push_back(in.name);
    const Stage* s = resolver_(in.stage);
    if (!s) throw std::logic_error("stage " + stage.name() + " names unknown upstream " + in.stage);
    inputs[in.name] = in.overrides.empty()
                          ? &add(*s, config)
                          : &add(*s, config.with(in.overrides, stage.name() + " input " + in.name));
  }
  Manifest m = make_manifest(stage, config, inputs);
  std::string key = m.key();
  if (auto it = by_key_.find(key); it != by_key_.end()) return *it->second;

  auto t = std::make_unique<Task>();
  t->index = tasks_.size();
  t->label = label_for(stage, config);
  t->stage = &stage;
  t->config = config;
  t->inputs = inputs;
  t->input_order = std::move(order);
  t->manifest = std::move(m);
  t->key = key;
  for (auto& [name, up] : inputs) up->dependents.push_back(t.get());
  Task* raw = t.get();
  for (auto& problem : stage.preflight(config))
    if (std::find(preflight_problems_.begin(), preflight_problems_.end(), problem) ==
        preflight_problems_.end())
      preflight_problems_.push_back(std::move(problem));
  tasks_.push_back(std::move(t));
  by_key_[key] = raw;
  return *raw;
}

TaskGraph TaskGraph::build(const io::Config& config, const std::vector<std::string>& targets) {
  // No target named: the config's own `targets:` list, if it has one.
  if (targets.empty() && !config.default_targets().empty()) {
    try {
      return build(config, config.default_targets());
    } catch (const UnknownTarget& e) {
      throw UnknownTarget(config.default_targets_location().str() + ": targets: " + e.what());
    }
  }
  TaskGraph g;
  g.set_base(config);
  // Experiments first: an unknown target stage is a configuration error.
  std::vector<std::string> problems;
  for (const auto& [name, e] : config.experiments())
    if (!find_stage(e.target))
      problems.push_back(e.location.str() + ": experiment " + name + ": unknown target stage '" +
                         e.target + "'");
  if (!problems.empty()) throw io::ConfigError(problems);

  auto add_experiment = [&](const io::Experiment& e) {
    const Stage* s = find_stage(e.target);
    for (const auto& point : e.points())
      g.add(*s, config.with(point, e.location.str() + " (experiment " + e.name + ")"));
  };
  if (targets.empty()) {
    // What the paper needs: every experiment and every stage that publishes
    // files (the figures), which pull in their own inputs. A config with
    // neither runs every stage at its base point.
    bool any = false;
    for (const auto& [name, e] : config.experiments()) {
      add_experiment(e);
      any = true;
    }
    for (const Stage* s : all_stages())
      if (s->has_exports() && s->in_default_run(config)) {
        g.add(*s, config);
        any = true;
      }
    if (!any)
      for (const Stage* s : all_stages()) g.add(*s, config);
    if (!g.preflight_problems_.empty()) throw io::ConfigError(g.preflight_problems_);
    return g;
  }
  for (const auto& name : targets) {
    if (name == "figures" && !find_stage(name) && !config.experiments().count(name)) {
      // Every stage that publishes files: the figures and the movie.
      for (const Stage* s : all_stages())
        if (s->has_exports() && s->in_default_run(config)) g.add(*s, config);
      continue;
    }
    if (const Stage* s = find_stage(name)) {
      g.add(*s, config);
    } else if (auto it = config.experiments().find(name); it != config.experiments().end()) {
      add_experiment(it->second);
    } else {
      std::string valid;
      std::vector<std::string> names;
      for (const Stage* st : all_stages()) names.push_back(st->name());
      for (const auto& [n, e] : config.experiments()) names.push_back(n);
      names.push_back("figures");
      for (const auto& n : names)
        valid += (valid.empty() ? "" : ", ") + n + (n == "figures" ? " (every figure)" : "");
      const std::string near = io::nearest_word(name, names);
      throw UnknownTarget("unknown target '" + name + "'" +
                          (near.empty() ? "" : "; did you mean '" + near + "'?") +
                          " The targets are: " + valid);
    }
  }
  if (!g.preflight_problems_.empty()) throw io::ConfigError(g.preflight_problems_);
  return g;
}

const Task* TaskGraph::find_by_label(const std::string& label) const {
  for (const auto& t : tasks_)
    if (t->label == label) return t.get();
  return nullptr;
}

}  // namespace granudrag::pipeline
