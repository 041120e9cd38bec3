// Where the tasks of a graph compute.
//
// An Executor brings every task of a graph to an outcome -- cached,
// computed, failed or skipped -- computing a task only once all its inputs
// are in the store and never running anything downstream of a failed task.
// run_graph() (pipeline/runner.h) hands it the graph, then exports and
// counts the same way whichever executor ran, so the choice of executor
// changes where a task computes, never what it writes: both end in
// compute_task() and ArtifactStore::save.
//
//   LocalExecutor  the thread pool of `granudrag run -j N` (the default)
//   SlurmExecutor  one SLURM job per task running `granudrag run-task`
//                  (pipeline/executor_slurm.h)
#pragma once

#include <vector>

#include "pipeline/runner.h"

namespace granudrag::pipeline {

class Executor {
 public:
  virtual ~Executor() = default;
  // Fills `outcomes` (by task index, already sized to the graph).
  virtual void execute(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                       ProgressBoard& board, std::vector<TaskOutcome>& outcomes) = 0;
};

// Up to options.jobs tasks at once on threads of this process, lowest index
// first among the ready ones; each holds its artifact's flock while it
// checks and computes.
class LocalExecutor final : public Executor {
 public:
  void execute(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
               ProgressBoard& board, std::vector<TaskOutcome>& outcomes) override;
};

}  // namespace granudrag::pipeline
