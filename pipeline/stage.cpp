#include "pipeline/stage.h"

#include <stdexcept>

namespace granudrag::pipeline {

StageContext::StageContext(const Stage& stage, const io::Config& config,
                           std::map<std::string, const io::ArtifactData*> inputs,
                           TaskProgress& progress, int threads)
    : stage_(stage),
      config_(config),
      inputs_(std::move(inputs)),
      progress_(progress),
      threads_(threads) {
  for (const auto& k : stage.keys()) declared_.insert(k);
  for (const auto& [name, data] : inputs_) input_names_.push_back(name);
  if (!inputs_.empty())
    for (const StageInput& in : stage.inputs(config)) input_points_[in.name] = in.overrides;
}

const std::map<std::string, io::Value>& StageContext::input_point(const std::string& name) const {
  auto it = input_points_.find(name);
  if (it == input_points_.end())
    throw std::logic_error("stage " + stage_.name() + " has no input " + name);
  return it->second;
}

void StageContext::require(const std::string& key) const {
  if (!declared_.count(key))
    throw std::logic_error("stage " + stage_.name() + " reads undeclared key " + key);
}

const io::Value& StageContext::param(const std::string& key) const {
  require(key);
  return config_.value(key);
}
bool StageContext::param_in_manifest(const std::string& key) const {
  require(key);
  return io::enters_manifest(config_.schema().find(key), config_.value(key));
}
double StageContext::real(const std::string& key) const {
  require(key);
  return config_.real(key);
}
std::int64_t StageContext::integer(const std::string& key) const {
  require(key);
  return config_.integer(key);
}
bool StageContext::boolean(const std::string& key) const {
  require(key);
  return config_.boolean(key);
}
const std::string& StageContext::string(const std::string& key) const {
  require(key);
  return config_.string(key);
}
const std::vector<double>& StageContext::real_list(const std::string& key) const {
  require(key);
  return config_.real_list(key);
}

std::vector<StageInput> Stage::inputs(const io::Config&) const {
  std::vector<StageInput> out;
  for (const auto& up : upstream()) out.push_back({up, up, {}});
  return out;
}

const io::ArtifactData& StageContext::input(const std::string& name) const {
  auto it = inputs_.find(name);
  if (it == inputs_.end() || !it->second)
    throw std::logic_error("stage " + stage_.name() + " has no input " + name);
  return *it->second;
}

}  // namespace granudrag::pipeline
