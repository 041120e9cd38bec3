// The task graph of a configuration.
//
// A task is one stage evaluated at one parameter point. Its key is computed
// before anything runs: the manifest holds the stage's declared parameters
// and its upstream tasks' keys, so keys propagate down the graph without
// opening a single artifact. Tasks with equal keys are one task: sweep
// points that differ only in a downstream key (a drag force) share their
// upstream (size, pack, ...) automatically.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/config.h"
#include "pipeline/manifest.h"
#include "pipeline/stage.h"

namespace granudrag::pipeline {

struct Task {
  std::size_t index = 0;  // position in dependency order
  std::string label;      // "size", or "drag[F_drag=0.02]" for a sweep point
  const Stage* stage = nullptr;
  io::Config config;                     // the full parameter point
  std::map<std::string, Task*> inputs;   // upstream name -> task
  std::vector<std::string> input_order;  // input names in the order the stage listed them
  std::vector<Task*> dependents;
  Manifest manifest;
  std::string key;
};

class UnknownTarget : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

using StageResolver = std::function<const Stage*(const std::string&)>;

class TaskGraph {
 public:
  // `resolver` maps upstream names to stages (default: the registry).
  explicit TaskGraph(StageResolver resolver = find_stage) : resolver_(std::move(resolver)) {}

  // Every task needed for `targets` (stage or experiment names). Empty: every
  // experiment and every exporting stage (the figures), or, when the config
  // has neither, every stage at the base point.
  static TaskGraph build(const io::Config& config, const std::vector<std::string>& targets);

  // Adds (or finds) the task of `stage` at `config` with its upstream chain.
  Task& add(const Stage& stage, const io::Config& config);
  // The configuration labels are relative to: a task's label lists the keys
  // that differ from it among those its stage and upstream stages read
  // ("drag[drag.force=0.02,scene.Delta=15]"), so a label names the same
  // physical task whichever experiment asked for it.
  void set_base(const io::Config& base) { base_ = base; has_base_ = true; }
  const io::Config* base() const { return has_base_ ? &base_ : nullptr; }
  const StageResolver& resolver() const { return resolver_; }

  const std::vector<std::unique_ptr<Task>>& tasks() const { return tasks_; }
  const Task* find_by_label(const std::string& label) const;

 private:
  std::string label_for(const Stage& stage, const io::Config& config) const;
  StageResolver resolver_;
  io::Config base_;
  bool has_base_ = false;
  std::vector<std::unique_ptr<Task>> tasks_;
  std::map<std::string, Task*> by_key_;
  std::vector<std::string> preflight_problems_;  // from Stage::preflight, in order, once each
};

Manifest make_manifest(const Stage& stage, const io::Config& config,
                       const std::map<std::string, Task*>& inputs);

}  // namespace granudrag::pipeline
