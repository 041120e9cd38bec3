// The SLURM executor (design in pipeline/executor_slurm.h): a poll loop that
// submits ready tasks with sbatch, follows them with squeue, and settles
// each job that left the queue by looking at the store, then at scontrol
// and the job's log when its artifact is missing.
#include "pipeline/executor_slurm.h"

#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "io/sha256.h"

namespace granudrag::pipeline {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

struct CommandResult {
  int exit_code = -1;  // -1: did not run or did not exit normally
  std::string output;  // stdout and stderr together
};

CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) {
    r.output = "cannot run: " + command;
    return r;
  }
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
  int status = ::pclose(p);
  if (status != -1 && WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  std::size_t b = s.find_first_not_of(" \n");
  return b == std::string::npos ? "" : s.substr(b);
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

struct QueuedJob {
  std::string id;
  std::string state;
};

// squeue's view of this user's granudrag jobs, by job name.
std::optional<std::multimap<std::string, QueuedJob>> list_queue(std::string* error) {
  CommandResult r = run_shell("squeue --me -h -o '%i %j %T'");
  if (r.exit_code != 0) {
    if (error) *error = trimmed(r.output);
    return std::nullopt;
  }
  std::multimap<std::string, QueuedJob> jobs;
  for (const auto& line : split_lines(r.output)) {
    std::istringstream fields(line);
    std::string id, name, state;
    if (!(fields >> id >> name >> state)) continue;
    if (name.rfind("gd-", 0) != 0) continue;
    jobs.emplace(name, QueuedJob{id, state});
  }
  return jobs;
}

// States after which a job no longer runs (squeue lists them for a moment).
bool state_is_final(const std::string& s) {
  for (const char* f : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED",
                        "OUT_OF_MEMORY", "BOOT_FAIL", "DEADLINE", "SPECIAL_EXIT", "REVOKED"})
    if (s.rfind(f, 0) == 0) return true;
  return false;
}

bool state_is_running(const std::string& s) {
  for (const char* r :
       {"RUNNING", "COMPLETING", "CONFIGURING", "STAGE_OUT", "SIGNALING", "RESIZING"})
    if (s == r) return true;
  return false;
}

// JobState, Reason and ExitCode of a job from `scontrol show job -o`; empty
// when the controller no longer knows it.
std::map<std::string, std::string> job_record(const std::string& id) {
  std::map<std::string, std::string> fields;
  CommandResult r = run_shell("scontrol show job -o " + shell_quote(id));
  if (r.exit_code != 0) return fields;
  std::istringstream in(r.output);
  for (std::string token; in >> token;) {
    auto eq = token.find('=');
    if (eq != std::string::npos) fields.emplace(token.substr(0, eq), token.substr(eq + 1));
  }
  return fields;
}

std::string log_tail(const fs::path& log, std::size_t max_lines) {
  std::ifstream in(log);
  if (!in) return "  (no log " + log.string() + ": the job never started)";
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (last.size() > max_lines) last.pop_front();
  }
  if (last.empty()) return "  (log " + log.string() + " is empty)";
  std::string out = "  log " + log.string() + " ends:";
  for (const auto& l : last) out += "\n  | " + l;
  return out;
}

enum class Phase { Waiting, Queued, Running, Settled };

struct Tracked {
  Phase phase = Phase::Waiting;
  std::string job_name;
  std::string job_id;
  std::optional<Clock::time_point> left_queue;  // when squeue stopped listing it
};

}  // namespace

std::string slurm_job_name(const std::string& key, const fs::path& cache_root) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(fs::absolute(cache_root), ec);
  if (ec) canonical = fs::absolute(cache_root);
  return "gd-" + key.substr(0, 16) + "-" + io::sha256_hex(canonical.string()).substr(0, 6);
}

fs::path slurm_log_path(const fs::path& cache_root, const std::string& stage,
                        const std::string& key) {
  return cache_root / "slurm" / (stage + "-" + key.substr(0, 16) + ".log");
}

void SlurmExecutor::execute(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                            ProgressBoard& board, std::vector<TaskOutcome>& outcomes) {
  const auto& tasks = graph.tasks();
  const std::size_t n = tasks.size();
  const std::set<std::size_t> forced = forced_tasks(graph, options.force);
  const fs::path cache_root = fs::absolute(store.root());
  auto warn = [&](const std::string& w) { board.log(w); };

  std::vector<Tracked> tracked(n);
  auto settle = [&](std::size_t i, TaskOutcome out) {
    tracked[i].phase = Phase::Settled;
    outcomes[i] = std::move(out);
  };

  // The queue first, then the artifacts: a job that finishes in between is
  // seen as an artifact rather than missed by both.
  std::string queue_error;
  std::optional<std::multimap<std::string, QueuedJob>> queue;
  if (options_.dry_run) {
    queue = list_queue(&queue_error);  // a dry run needs no SLURM: adopt what it sees
    if (!queue) queue.emplace();
  }
  for (auto failing_since = Clock::now(); !queue && !(queue = list_queue(&queue_error));) {
    // Nothing is submitted yet, so a SLURM that is not there is an error at
    // once (no commands) or within start_retry_seconds (no controller).
    if (run_shell("command -v squeue && command -v sbatch").exit_code != 0)
      throw std::runtime_error(
          "no SLURM here: squeue or sbatch is not on PATH (run on a login node, or use "
          "--executor local)");
    if (std::chrono::duration<double>(Clock::now() - failing_since).count() >
        options_.start_retry_seconds)
      throw std::runtime_error("no SLURM controller reachable: squeue failed for " +
                               std::to_string(static_cast<int>(options_.start_retry_seconds)) +
                               " s: " + queue_error);
    board.log("slurm: squeue failed (" + queue_error + "); retrying");
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  if (!options_.dry_run)
    fs::create_directories(cache_root / "slurm");  // sbatch --output needs the folder
  int adopted = 0;
  for (const auto& t : tasks) {
    Tracked& tr = tracked[t->index];
    tr.job_name = slurm_job_name(t->key, cache_root);
    auto [first, last] = queue->equal_range(tr.job_name);
    for (auto it = first; it != last; ++it) {
      if (state_is_final(it->second.state)) continue;
      tr.job_id = it->second.id;
      tr.phase = state_is_running(it->second.state) ? Phase::Running : Phase::Queued;
      board.log(t->label + ": already in the queue as SLURM job " + tr.job_id + " (" +
                it->second.state + "), waiting for it");
      ++adopted;
      break;
    }
    if (tr.phase != Phase::Waiting || forced.count(t->index)) continue;
    if (store.load(t->stage->name(), t->key, warn)) {
      TaskOutcome out;
      out.kind = TaskOutcome::Kind::Cached;
      out.path = store.path_for(t->stage->name(), t->key);
      if (options.log_cached) board.log(t->label + ": cached  " + out.path.string());
      settle(t->index, out);
    }
  }
  if (adopted > 0)
    board.log("slurm: " + std::to_string(adopted) + " job(s) of an earlier run still queued");

  auto counts_line = [&] {
    int waiting = 0, queued = 0, running = 0, done = 0, failed = 0, skipped = 0;
    for (std::size_t i = 0; i < n; ++i) {
      switch (tracked[i].phase) {
        case Phase::Waiting:
          ++waiting;
          break;
        case Phase::Queued:
          ++queued;
          break;
        case Phase::Running:
          ++running;
          break;
        case Phase::Settled:
          switch (outcomes[i].kind) {
            case TaskOutcome::Kind::Cached:
            case TaskOutcome::Kind::Computed:
              ++done;
              break;
            case TaskOutcome::Kind::Failed:
              ++failed;
              break;
            case TaskOutcome::Kind::Skipped:
              ++skipped;
              break;
          }
          break;
      }
    }
    std::ostringstream s;
    s << "slurm: " << waiting + queued << " pending (" << queued << " in the queue), " << running
      << " running, " << done << " done, " << failed << " failed";
    if (skipped) s << ", " << skipped << " skipped";
    s << " of " << n;
    return s.str();
  };

  const std::string threads = std::to_string(std::max(1, options.threads));
  auto sbatch_command = [&](const Task& t) {
    std::string job = "exec " + shell_quote(options_.granudrag.string()) + " run-task " +
                      shell_quote(options_.config.string()) + " --cache " +
                      shell_quote(cache_root.string()) + " --key " + t.key + " --threads " +
                      threads;
    for (const auto& target : options_.targets) job += " --target " + shell_quote(target);
    if (forced.count(t.index)) job += " --force";
    std::string cmd = "sbatch --parsable --job-name=" + tracked[t.index].job_name + " --output=" +
                      shell_quote(slurm_log_path(cache_root, t.stage->name(), t.key).string()) +
                      " --open-mode=truncate --cpus-per-task=" + threads;
    if (!options_.partition.empty()) cmd += " --partition=" + shell_quote(options_.partition);
    for (const auto& a : options_.sbatch_args) cmd += " " + shell_quote(a);
    cmd += " --wrap=" + shell_quote(job);
    return cmd;
  };
  if (options_.dry_run) {
    int would = 0;
    std::set<std::size_t> pending;  // would be submitted, or is in the queue already
    for (const auto& t : tasks)
      if (tracked[t->index].phase != Phase::Settled) pending.insert(t->index);
    for (const auto& t : tasks) {
      if (tracked[t->index].phase != Phase::Waiting) continue;
      std::string after;
      for (const auto& [name, up] : t->inputs)
        if (pending.count(up->index)) after += (after.empty() ? "" : ", ") + up->label;
      board.log("slurm dry run: " + t->label +
                (after.empty() ? " (inputs cached: submitted at once)"
                               : " (submitted once " + after + " completed)"));
      board.log("  " + sbatch_command(*t));
      TaskOutcome out;
      out.kind = TaskOutcome::Kind::Skipped;
      out.message = "dry run: not submitted";
      settle(t->index, out);
      ++would;
    }
    board.log("slurm dry run: " + std::to_string(would) + " job(s) would be submitted, none was");
    return;
  }
  auto sbatch = [&](const Task& t, std::string* error) -> std::optional<std::string> {
    CommandResult r = run_shell(sbatch_command(t));
    std::string id;
    auto lines = split_lines(r.output);
    if (r.exit_code == 0 && !lines.empty()) {
      id = trimmed(lines.back());
      id = id.substr(0, id.find(';'));  // "123;cluster" on a federation
    }
    if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
      *error = "sbatch failed (exit " + std::to_string(r.exit_code) + "): " + trimmed(r.output);
      return std::nullopt;
    }
    return id;
  };

  // Why a job that left the queue has no artifact.
  auto failure_of = [&](const Task& t, const Tracked& tr) {
    auto rec = job_record(tr.job_id);
    std::string what = "SLURM job " + tr.job_id;
    if (rec.empty()) {
      what += " is no longer known to scontrol (state and exit code unknown)";
    } else {
      what += " " + rec["JobState"] + ", exit code " + rec["ExitCode"];
      if (!rec["Reason"].empty() && rec["Reason"] != "None") what += ", reason " + rec["Reason"];
    }
    what += ", and wrote no artifact\n" +
            log_tail(slurm_log_path(cache_root, t.stage->name(), t.key), 15);
    return what;
  };

  bool submission_broken = false;
  std::string submission_error;
  bool queue_failing = false;
  Clock::time_point queue_failing_since;
  std::string last_counts;
  while (true) {
    // Skip what can no longer run; submit what can.
    int in_flight = 0;
    for (const auto& tr : tracked)
      in_flight += tr.phase == Phase::Queued || tr.phase == Phase::Running;
    for (const auto& t : tasks) {
      const std::size_t i = t->index;
      if (tracked[i].phase != Phase::Waiting) continue;
      bool ready = true;
      const Task* failed_input = nullptr;
      for (const auto& [name, up] : t->inputs) {
        const bool settled = tracked[up->index].phase == Phase::Settled;
        const auto kind = outcomes[up->index].kind;
        if (settled && (kind == TaskOutcome::Kind::Failed || kind == TaskOutcome::Kind::Skipped))
          failed_input = up;
        if (!settled || failed_input) ready = false;
      }
      if (failed_input) {
        TaskOutcome out;
        out.kind = TaskOutcome::Kind::Skipped;
        out.message = "an upstream task failed";
        board.log(t->label + ": not run: " + failed_input->label + " did not complete");
        settle(i, out);
        continue;
      }
      if (!ready) continue;
      if (submission_broken) {
        TaskOutcome out;
        out.kind = TaskOutcome::Kind::Skipped;
        out.message = "not submitted: " + submission_error;
        settle(i, out);
        continue;
      }
      if (options_.max_jobs > 0 && in_flight >= options_.max_jobs) continue;
      std::string error;
      if (auto id = sbatch(*t, &error)) {
        tracked[i].job_id = *id;
        tracked[i].phase = Phase::Queued;
        ++in_flight;
        board.log(t->label + ": submitted as SLURM job " + *id + " (" + tracked[i].job_name + ")");
      } else {
        TaskOutcome out;
        out.kind = TaskOutcome::Kind::Failed;
        out.message = error;
        board.log(t->label + ": FAILED: " + error);
        settle(i, out);
        submission_broken = true;  // the next sbatch would fail alike
        submission_error = error;
      }
    }

    std::string counts = counts_line();
    if (counts != last_counts) board.set_status(counts);
    last_counts = counts;
    bool all_settled = true;
    for (const auto& tr : tracked) all_settled = all_settled && tr.phase == Phase::Settled;
    if (all_settled) break;

    std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_seconds));
    queue = list_queue(&queue_error);
    if (!queue) {
      if (!queue_failing) {
        queue_failing = true;
        queue_failing_since = Clock::now();
        board.log("slurm: squeue failed (" + queue_error + "); retrying");
      } else if (Clock::now() - queue_failing_since > std::chrono::minutes(10)) {
        for (std::size_t i = 0; i < n; ++i) {
          if (tracked[i].phase != Phase::Queued && tracked[i].phase != Phase::Running) continue;
          TaskOutcome out;
          out.kind = TaskOutcome::Kind::Failed;
          out.message = "SLURM job " + tracked[i].job_id +
                        ": squeue has failed for 10 minutes: " + queue_error;
          board.log(tasks[i]->label + ": FAILED: " + out.message);
          settle(i, out);
        }
      }
      continue;
    }
    queue_failing = false;

    for (const auto& t : tasks) {
      const std::size_t i = t->index;
      Tracked& tr = tracked[i];
      if (tr.phase != Phase::Queued && tr.phase != Phase::Running) continue;
      std::optional<std::string> state;
      auto [first, last] = queue->equal_range(tr.job_name);
      for (auto it = first; it != last; ++it)
        if (it->second.id == tr.job_id) state = it->second.state;
      if (state && !state_is_final(*state)) {
        tr.phase = state_is_running(*state) ? Phase::Running : Phase::Queued;
        continue;
      }
      // Left the queue: done when its artifact is there and verifies.
      const std::string& stage = t->stage->name();
      std::string problem;
      ArtifactState as = store.check(stage, t->key, &problem);
      if (as == ArtifactState::Valid) {
        TaskOutcome out;
        out.kind = TaskOutcome::Kind::Computed;
        out.path = store.path_for(stage, t->key);
        if (auto prov = store.provenance(stage, t->key)) out.seconds = prov->wall_seconds;
        char buf[96];
        std::snprintf(buf, sizeof buf, " (SLURM job %s, %.2f s)", tr.job_id.c_str(), out.seconds);
        board.log(t->label + ": computed " + out.path.string() + buf);
        settle(i, out);
        continue;
      }
      if (!tr.left_queue) tr.left_queue = Clock::now();
      if (as == ArtifactState::Missing) {
        // A job that completed cleanly may still be ahead of the
        // filesystem's view here (NFS attribute caching): give it a while.
        auto rec = job_record(tr.job_id);
        const bool clean = rec["JobState"] == "COMPLETED" && rec["ExitCode"] == "0:0";
        const double waited = std::chrono::duration<double>(Clock::now() - *tr.left_queue).count();
        if (clean && waited < options_.artifact_grace_seconds) continue;
      }
      TaskOutcome out;
      out.kind = TaskOutcome::Kind::Failed;
      out.message = as == ArtifactState::Corrupt
                        ? "SLURM job " + tr.job_id + " left an artifact that does not verify (" +
                              problem + ")"
                        : failure_of(*t, tr);
      board.log(t->label + ": FAILED: " + out.message);
      settle(i, out);
    }
  }
}

}  // namespace granudrag::pipeline
