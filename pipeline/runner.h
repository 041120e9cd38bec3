// Runs a task graph through the artifact store: skips what is cached,
// computes the rest in dependency order, independent tasks in parallel (up
// to `jobs` at once), and reports per task. A task that throws writes no
// artifact; its dependents are skipped; the run reports failure.
//
// Where the tasks compute is an Executor's business (pipeline/executor.h):
// the local thread pool (the default) or SLURM jobs. Whichever runs them,
// one task is computed by compute_task(), so an artifact is the same file
// with the same key and the same bytes.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "pipeline/graph.h"
#include "pipeline/progress.h"
#include "pipeline/store.h"

namespace granudrag::pipeline {

struct RunOptions {
  int jobs = 1;                   // tasks at once
  int threads = 1;                // threads inside one task (results do not depend on it)
  std::set<std::string> force;    // stages to recompute (with everything below them)
  bool log_cached = true;         // print a line for every cached task
  bool overall_status = true;     // keep the board's "k/N tasks done, ETA" line
  std::filesystem::path out_dir;  // where stages' exports (figures) go; empty: none
  // Take the per-artifact flock while checking and computing a task. Off in
  // a SLURM job: flock is not reliable on a cache shared across hosts (NFS),
  // and the temp-file-and-rename of ArtifactStore::save suffices there.
  bool lock_artifacts = true;
  // What --version prints, as key -> value, for the provenance sidecars.
  std::map<std::string, std::string> software;
};

struct TaskOutcome {
  enum class Kind { Cached, Computed, Failed, Skipped };
  Kind kind = Kind::Skipped;
  std::string message;
  std::filesystem::path path;
  double seconds = 0;
};

struct RunSummary {
  std::vector<TaskOutcome> outcomes;  // by task index
  int cached = 0, computed = 0, failed = 0, skipped = 0;
  std::vector<std::filesystem::path> exported;  // files written into out_dir
  bool ok() const { return failed == 0 && skipped == 0; }
};

class Executor;

// Runs the graph on the local thread pool.
RunSummary run_graph(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                     ProgressBoard& board);
// Runs the graph on `executor`, then exports and counts as above.
RunSummary run_graph(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                     ProgressBoard& board, Executor& executor);

// The tasks `options.force` recomputes: the forced stages and everything
// downstream of them.
std::set<std::size_t> forced_tasks(const TaskGraph& graph, const std::set<std::string>& force);

// Computes one task whose inputs are cached, in this process: loads the
// inputs, runs the stage (a search runs its probes), saves the artifact.
// Unless `forced`, a valid cached artifact is returned as Cached instead.
// With options.lock_artifacts the artifact's flock is held throughout.
TaskOutcome compute_task(const Task& task, const TaskGraph& graph, ArtifactStore& store,
                         const RunOptions& options, ProgressBoard& board, bool forced);

// The board's line for what compute_task did: "<label>: computed <path>
// (<where>1.23 s)", "cached  <path>" (when options.log_cached), or a
// warning "FAILED: <message>". `where` names where it ran ("" here).
void log_outcome(ProgressBoard& board, const Task& task, const TaskOutcome& out,
                 const RunOptions& options, const std::string& where = "");

// Status of each task without running anything.
struct TaskStatus {
  enum class State { Cached, Missing, Stale, Corrupt };
  const Task* task = nullptr;
  State state = State::Missing;
  std::vector<std::string> reasons;
  std::filesystem::path path;
};

std::vector<TaskStatus> graph_status(const TaskGraph& graph, const ArtifactStore& store);
const char* state_name(TaskStatus::State s);

}  // namespace granudrag::pipeline
