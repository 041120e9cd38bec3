// Runs the tasks of a graph as SLURM jobs.
//
// Each task whose inputs are in the store is submitted as a job,
//   sbatch --job-name=gd-<key16>-<cache6> --output=<cache>/slurm/<stage>-<key16>.log
//          --wrap "granudrag run-task CONFIG --cache CACHE --key KEY [--target T]..."
// and the job computes exactly that task into the shared cache through
// compute_task() and ArtifactStore::save, as a local run would.
//
// Arrays: the tasks of one stage that become ready in the same poll go out
// as one job array (sbatch --array=0-(k-1)) whose element i runs the i-th
// task's run-task line and writes that task's log; a restarted submitter
// maps the array's elements back to tasks through the key list written
// before the array is submitted. `--max-jobs` counts elements.
//
// Local tasks: a stage whose tasks take well under a second
// (Stage::runs_on_submitter: size, steady, fit, the figures) is computed by
// the submitting process itself, as Snakemake's localrules, so a sweep does
// not queue hundreds of sub-second jobs.
//
// Resources: each job asks for --time, --mem and --cpus-per-task from the
// config keys slurm.<stage>.minutes, .mem_mb and .cpus (defaults from the
// paper profile's measured costs); --sbatch-arg options come after them and
// override them.
//
// Dependencies: the submitting process waits and submits a task once its
// inputs have landed in the cache, rather than chaining jobs with
// --dependency=afterok. That way a job only ever starts when its inputs
// are verified artifacts, a failed job cannot leave dependents pending
// forever (afterok does unless the cluster sets kill_invalid_depend), and a
// restarted submitter needs no knowledge of an earlier one's job chains.
// The sweeps are wide and shallow (size, pack, equilibrate, drag, steady),
// so waiting costs a few polls per level.
//
// Polling: every poll interval the executor lists its jobs with
// `squeue --me -h -o "%i %j %T"`. A job that has left the queue is done if
// its artifact is valid, else failed: the failure names the job id, the
// state and exit code from `scontrol show job -o` (kept MinJobAge seconds;
// no sacct is needed) and the tail of the job's log. Dependents of a
// failed task are skipped. `scancel` is one such failure.
//
// Resumption: the job name carries the first 16 hex digits of the task key
// and a tag of the cache folder, so a restarted submitter finds what it
// submitted before: a task with a valid artifact is cached, a task whose job
// is still queued or running is adopted and waited for, never resubmitted.
// The queue is listed before the artifacts are checked, so a job finishing
// in between is seen as an artifact, not missed by both.
//
// No lock is held across hosts: jobs run with RunOptions::lock_artifacts
// off (see compute_task), since flock is not reliable on NFS.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/executor.h"

namespace granudrag::pipeline {

struct SlurmOptions {
  std::filesystem::path granudrag;       // the executable the jobs run (visible on the nodes)
  std::filesystem::path config;          // the config file (visible on the nodes)
  std::vector<std::string> targets;      // the --target list the graph was built from
  std::string partition;                 // empty: the cluster's default
  int max_jobs = 0;                      // jobs queued or running at once; 0: no limit
  std::vector<std::string> sbatch_args;  // passed to sbatch as they are
  double poll_seconds = 2.0;             // between squeue calls
  // How long a job that left the queue "COMPLETED" may take for its
  // artifact to become visible (attribute caching on NFS) before it counts
  // as failed.
  double artifact_grace_seconds = 30.0;
  // Print the sbatch command of every task that would be submitted, in
  // dependency order, and submit nothing (no SLURM needs to be reachable).
  bool dry_run = false;
  // Before anything is submitted, how long squeue may fail before the run
  // stops with "no SLURM controller reachable" (once jobs are out, the
  // submitter keeps retrying for 10 minutes instead). Without squeue or
  // sbatch on PATH it stops at once.
  double start_retry_seconds = 15.0;
};

class SlurmExecutor final : public Executor {
 public:
  explicit SlurmExecutor(SlurmOptions options) : options_(std::move(options)) {}
  void execute(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
               ProgressBoard& board, std::vector<TaskOutcome>& outcomes) override;

 private:
  SlurmOptions options_;
};

// The 6 hex digits that tell this cache's jobs from another's: of the
// SHA-256 of the cache folder's canonical path.
std::string slurm_cache_tag(const std::filesystem::path& cache_root);
// The job name of a task: "gd-<first 16 hex digits of key>-<6 of the cache tag>".
std::string slurm_job_name(const std::string& key, const std::filesystem::path& cache_root);
// The name of a job array of ready tasks of one stage:
// "gda-<key16 of its first task>-<cache tag>"; its key list (one full key
// per line, line i for element i) is <cache>/slurm/<name>.keys.
std::string slurm_array_job_name(const std::string& first_key,
                                 const std::filesystem::path& cache_root);
std::filesystem::path slurm_array_keys_path(const std::filesystem::path& cache_root,
                                            const std::string& array_job_name);
// The log file of a task's job: <cache>/slurm/<stage>-<key16>.log.
std::filesystem::path slurm_log_path(const std::filesystem::path& cache_root,
                                     const std::string& stage, const std::string& key);

}  // namespace granudrag::pipeline
