// A pipeline stage: one file in pipeline/stages/ that declares its upstream
// stages and the parameter keys it reads (as a DVC stage does), and computes
// one artifact from them. Only the declared keys enter the artifact key, so
// editing an unrelated key never reruns the stage; reading an undeclared key
// through StageContext is a programming error and throws.
//
// Adding a stage: write pipeline/stages/<name>.cpp defining a Stage subclass
// and a `const Stage& <name>_stage()` accessor, add that accessor to
// all_stages() in pipeline/stages.cpp, and bump `version()` whenever the
// stage's output for the same inputs changes.
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "io/artifact_file.h"
#include "io/config.h"

namespace granudrag::pipeline {

// Progress of one running task; thread-safe to call from the task's thread.
class TaskProgress {
 public:
  virtual ~TaskProgress() = default;
  // `done` of `total` units (e.g. steps); total <= 0 means unknown.
  virtual void update(double done, double total, const std::string& unit) = 0;
  virtual void note(const std::string& message) = 0;
};

class Stage;

// One finished probe of a search stage: the overrides it was run with, its
// artifact key and its content.
struct Probe {
  std::map<std::string, io::Value> overrides;
  std::string key;
  const io::ArtifactData* data = nullptr;
};

class StageContext {
 public:
  StageContext(const Stage& stage, const io::Config& config,
               std::map<std::string, const io::ArtifactData*> inputs, TaskProgress& progress,
               int threads);  // input names default to the map's (sorted) order

  const io::Value& param(const std::string& key) const;
  // Whether the key's value enters this task's manifest (io::enters_manifest).
  bool param_in_manifest(const std::string& key) const;
  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& real_list(const std::string& key) const;

  const io::ArtifactData& input(const std::string& name) const;
  // The overrides input `name` was listed with by Stage::inputs (its sweep
  // point: key -> value, as typed values); empty for a plain upstream.
  const std::map<std::string, io::Value>& input_point(const std::string& name) const;
  // The names of this task's inputs, in the order Stage::inputs() listed them.
  const std::vector<std::string>& input_names() const { return input_names_; }
  void set_input_names(std::vector<std::string> names) { input_names_ = std::move(names); }
  // For a stage with extendable_keys(): a cached artifact of the same task
  // made with smaller values of those keys (set by the runner), or null. The
  // stage may continue it, provided the result is bit for bit the one it
  // would compute from scratch; otherwise it ignores it.
  const io::ArtifactData* extend_from() const { return extend_from_; }
  void set_extend_from(const io::ArtifactData* a) { extend_from_ = a; }
  // For a SearchStage: the probes run so far (set by the runner).
  const std::vector<Probe>& probes() const { return probes_; }
  void set_probes(std::vector<Probe> p) { probes_ = std::move(p); }
  TaskProgress& progress() const { return progress_; }
  int threads() const { return threads_; }

 private:
  void require(const std::string& key) const;
  const Stage& stage_;
  const io::Config& config_;
  std::set<std::string> declared_;
  std::map<std::string, const io::ArtifactData*> inputs_;
  TaskProgress& progress_;
  int threads_;
  std::vector<Probe> probes_;
  std::vector<std::string> input_names_;
  std::map<std::string, std::map<std::string, io::Value>> input_points_;
  const io::ArtifactData* extend_from_ = nullptr;
};

// A file a stage publishes into the run's output folder (a figure's PNG and
// the table behind it), made from its artifact, cached or fresh.
struct ExportFile {
  std::string name;  // relative path inside the output folder
  std::vector<std::uint8_t> contents;
};

struct StageResult {
  io::ArtifactData data;
  nlohmann::json summary = nlohmann::json::object();  // headline numbers
  bool extended = false;  // run() continued ctx.extend_from() (recorded in the provenance only)
};

// One input of a task: the artifact of `stage` evaluated at this task's
// configuration with `overrides` applied, visible to the stage as `name`.
struct StageInput {
  std::string name;
  std::string stage;
  std::map<std::string, io::Value> overrides;
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string name() const = 0;
  virtual int version() const = 0;
  virtual std::string description() const = 0;
  // Upstream stage names; each becomes an input of the same name.
  virtual std::vector<std::string> upstream() const = 0;
  // The inputs at `config`. By default one per upstream() name at the same
  // configuration; a stage that needs several points of one upstream stage
  // (seeds, sweep points) overrides this. Keys that shape the list must be
  // among keys() so that the list enters the manifest.
  virtual std::vector<StageInput> inputs(const io::Config& config) const;
  // The parameter keys this stage reads (and only these enter its key).
  virtual std::vector<std::string> keys() const = 0;
  virtual StageResult run(const StageContext& ctx) const = 0;
  // What can be found wrong with `config` before anything runs (a scene that
  // cannot be built, a time step beyond its stability bound), as
  // "file:line: key = value ..." problems; the graph refuses a config with
  // any (TaskGraph::build). Default: nothing beyond the schema's checks.
  virtual std::vector<std::string> preflight(const io::Config&) const { return {}; }
  // Real-valued keys (among keys()) whose larger value may continue a
  // cached artifact made with smaller ones (a longer run of the same drag):
  // the runner then hands that artifact to run() as ctx.extend_from(). The
  // first key orders the candidates (the largest value is taken). Default:
  // none.
  virtual std::vector<std::string> extendable_keys() const { return {}; }
  // Under --executor slurm, whether the submitting process computes this
  // stage's tasks itself instead of submitting a job (Snakemake's
  // localrules): for stages whose tasks take well under a second (the
  // system size, a steady-state analysis, the figures), where a job's
  // scheduling would cost more than the task. Results do not depend on it.
  virtual bool runs_on_submitter() const { return false; }
  // Files published from this stage's artifact (default: none).
  virtual bool has_exports() const { return false; }
  virtual std::vector<ExportFile> exports(const io::ArtifactData&) const { return {}; }
  // Whether a run that names no target (or the target "figures") computes
  // this exporting stage for `config`: a figure of a study the config does
  // not contain (no input) is left out rather than drawn empty.
  virtual bool in_default_run(const io::Config&) const { return true; }
};

// A stage whose inputs are found while it runs: a search that asks for one
// probe (a task of probe_stage() at this task's configuration plus the
// probe's overrides) at a time. Each probe is an ordinary cached task, so a
// rerun replays the search from the cache. The search must be a pure
// function of the probes' artifacts, so that the stage's key -- its declared
// keys, which must cover everything the probes read except the overridden
// ones -- determines its result.
class SearchStage : public Stage {
 public:
  virtual std::string probe_stage() const = 0;
  // The overrides of the next probe, or nullopt when the search is done.
  virtual std::optional<std::map<std::string, io::Value>> next_probe(
      const StageContext& ctx) const = 0;
};

// Every stage: the pipeline's own, then those registered by other libraries
// (the figures) at start-up.
const std::vector<const Stage*>& all_stages();
const Stage* find_stage(const std::string& name);  // nullptr if unknown
// Adds a stage to the registry (call before building graphs; not
// thread-safe). A second stage of the same name is refused.
void register_stage(const Stage* stage);

}  // namespace granudrag::pipeline
