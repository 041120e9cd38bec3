// The SLURM executor (design in pipeline/executor_slurm.h): a poll loop that
// submits ready tasks with sbatch, follows them with squeue, and settles
// each job that left the queue by looking at the store, then at scontrol
// and the job's log when its artifact is missing.
#include "pipeline/executor_slurm.h"

#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "io/sha256.h"
#include "pipeline/runner.h"
#include "pipeline/store.h"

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
  // -r: one line per array element ("123_4"), pending ones included.
  CommandResult r = run_shell("squeue --me -h -r -o '%i %j %T'");
  if (r.exit_code != 0) {
    if (error) *error = trimmed(r.output);
    return std::nullopt;
  }
  std::multimap<std::string, QueuedJob> jobs;
  for (const auto& line : split_lines(r.output)) {
    std::istringstream fields(line);
    std::string id, name, state;
    if (!(fields >> id >> name >> state)) continue;
    if (name.rfind("gd-", 0) != 0 && name.rfind("gda-", 0) != 0) continue;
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
  std::string job_name;                         // its own job's, or its array's
  std::string job_id;                           // "123", or "123_4" for element 4 of array job 123
  std::optional<Clock::time_point> left_queue;  // when squeue stopped listing it
};

}  // namespace

std::string slurm_cache_tag(const fs::path& cache_root) {
  std::error_code ec;
  fs::path canonical = fs::weakly_canonical(fs::absolute(cache_root), ec);
  if (ec) canonical = fs::absolute(cache_root);
  return io::sha256_hex(canonical.string()).substr(0, 6);
}

std::string slurm_job_name(const std::string& key, const fs::path& cache_root) {
  return "gd-" + key.substr(0, 16) + "-" + slurm_cache_tag(cache_root);
}

fs::path slurm_log_path(const fs::path& cache_root, const std::string& stage,
                        const std::string& key) {
  return cache_root / "slurm" / (stage + "-" + key.substr(0, 16) + ".log");
}

std::string slurm_array_job_name(const std::string& first_key, const fs::path& cache_root) {
  return "gda-" + slurm_job_name(first_key, cache_root).substr(3);
}

fs::path slurm_array_keys_path(const fs::path& cache_root, const std::string& array_job_name) {
  return cache_root / "slurm" / (array_job_name + ".keys");
}

namespace {

// The queue by task: the first 16 hex digits of a task's key -> the jobs
// computing it, a plain job's from its name, an array element's from the
// array's key list (line i of <cache>/slurm/<array name>.keys is element i).
std::multimap<std::string, QueuedJob> jobs_by_task(
    const std::multimap<std::string, QueuedJob>& queue, const fs::path& cache_root,
    const std::string& tag) {
  std::multimap<std::string, QueuedJob> out;
  std::map<std::string, std::vector<std::string>> array_keys;
  for (const auto& [name, job] : queue) {
    if (name.size() < tag.size() || name.compare(name.size() - tag.size(), tag.size(), tag) != 0)
      continue;  // another cache's
    if (name.rfind("gd-", 0) == 0) {
      out.emplace(name.substr(3, 16), job);
      continue;
    }
    auto [it, fresh] = array_keys.try_emplace(name);
    if (fresh) {
      std::ifstream in(slurm_array_keys_path(cache_root, name));
      for (std::string k; std::getline(in, k);) it->second.push_back(k);
    }
    const auto us = job.id.find('_');
    if (us == std::string::npos) continue;
    const std::string index = job.id.substr(us + 1);
    if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::size_t i = std::stoul(index);
    if (i < it->second.size()) out.emplace(it->second[i].substr(0, 16), job);
  }
  return out;
}

// The sbatch resources of a task's job: slurm.<stage>.minutes/mem_mb/cpus
// where the schema has them (the stages that run as jobs).
struct JobResources {
  std::string time;  // sbatch --time (minutes), empty: the cluster's default
  std::string mem;   // sbatch --mem (MiB), empty: the cluster's default
  int cpus = 1;
};

JobResources resources_of(const Task& t, int default_threads) {
  JobResources r;
  r.cpus = std::max(1, default_threads);
  const std::string p = "slurm." + t.stage->name() + ".";
  const auto& v = t.config.values();
  if (v.count(p + "minutes"))
    r.time = std::to_string(static_cast<long>(std::ceil(t.config.real(p + "minutes"))));
  if (v.count(p + "mem_mb")) r.mem = std::to_string(t.config.integer(p + "mem_mb"));
  if (v.count(p + "cpus") && t.config.integer(p + "cpus") > 0)
    r.cpus = static_cast<int>(t.config.integer(p + "cpus"));
  return r;
}

}  // namespace

void SlurmExecutor::execute(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                            ProgressBoard& board, std::vector<TaskOutcome>& outcomes) {
  const auto& tasks = graph.tasks();
  const std::size_t n = tasks.size();
  const std::set<std::size_t> forced = forced_tasks(graph, options.force);
  const fs::path cache_root = fs::absolute(store.root());
  auto warn = [&](const std::string& w) { board.warn(w); };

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
    board.warn("slurm: squeue failed (" + queue_error + "); retrying");
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }
  if (!options_.dry_run)
    fs::create_directories(cache_root / "slurm");  // sbatch --output needs the folder
  const std::string tag = "-" + slurm_cache_tag(cache_root);
  int adopted = 0;
  const auto queued_tasks = jobs_by_task(*queue, cache_root, tag);
  for (const auto& t : tasks) {
    Tracked& tr = tracked[t->index];
    tr.job_name = slurm_job_name(t->key, cache_root);
    auto [first, last] = queued_tasks.equal_range(t->key.substr(0, 16));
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

  // The sbatch command of a group of ready tasks of one stage: one job, or
  // one job array whose element i computes the i-th task (each writes its
  // own log, <cache>/slurm/<stage>-<key16>.log, as a plain job does).
  auto job_command = [&](const Task& t, const std::string& key, int cpus) {
    std::string job = shell_quote(options_.granudrag.string()) + " run-task " +
                      shell_quote(options_.config.string()) + " --cache " +
                      shell_quote(cache_root.string()) + " --key " + key + " --threads " +
                      std::to_string(cpus);
    for (const auto& target : options_.targets) job += " --target " + shell_quote(target);
    if (forced.count(t.index)) job += " --force";
    return job;
  };
  auto sbatch_command = [&](const std::vector<const Task*>& group, const std::string& job_name) {
    const Task& t = *group.front();
    const JobResources res = resources_of(t, options.threads);
    std::string cmd = "sbatch --parsable --job-name=" + job_name;
    std::string wrap;
    if (group.size() == 1) {
      cmd +=
          " --output=" + shell_quote(slurm_log_path(cache_root, t.stage->name(), t.key).string()) +
          " --open-mode=truncate";
      wrap = "exec " + job_command(t, t.key, res.cpus);
    } else {
      cmd += " --array=0-" + std::to_string(group.size() - 1) + " --output=/dev/null";
      wrap = "set --";
      for (const Task* g : group)
        wrap += " " + g->key + " " +
                shell_quote(slurm_log_path(cache_root, g->stage->name(), g->key).string());
      wrap += "; shift $((2 * SLURM_ARRAY_TASK_ID)); exec >\"$2\" 2>&1; exec " +
              job_command(t, "\"$1\"", res.cpus);
    }
    cmd += " --cpus-per-task=" + std::to_string(res.cpus);
    if (!res.time.empty()) cmd += " --time=" + res.time;
    if (!res.mem.empty()) cmd += " --mem=" + res.mem;
    if (!options_.partition.empty()) cmd += " --partition=" + shell_quote(options_.partition);
    for (const auto& a : options_.sbatch_args) cmd += " " + shell_quote(a);
    cmd += " --wrap=" + shell_quote(wrap);
    return cmd;
  };
  // Ready tasks that go out together: by stage and --force, in task order.
  auto group_ready = [&](const std::vector<const Task*>& ready) {
    std::vector<std::vector<const Task*>> groups;
    std::map<std::pair<std::string, bool>, std::size_t> at;
    for (const Task* t : ready) {
      auto k = std::make_pair(t->stage->name(), forced.count(t->index) > 0);
      auto it = at.find(k);
      if (it == at.end()) {
        at[k] = groups.size();
        groups.push_back({t});
      } else {
        groups[it->second].push_back(t);
      }
    }
    return groups;
  };
  auto name_of_group = [&](const std::vector<const Task*>& group) {
    return group.size() == 1 ? tracked[group.front()->index].job_name
                             : slurm_array_job_name(group.front()->key, cache_root);
  };
  if (options_.dry_run) {
    int would = 0, local = 0;
    std::set<std::size_t> pending;  // would be submitted, or is in the queue already
    for (const auto& t : tasks)
      if (tracked[t->index].phase != Phase::Settled) pending.insert(t->index);
    std::vector<const Task*> at_once;
    for (const auto& t : tasks) {
      if (tracked[t->index].phase != Phase::Waiting) continue;
      std::string after;
      for (const auto& [name, up] : t->inputs)
        if (pending.count(up->index)) after += (after.empty() ? "" : ", ") + up->label;
      if (t->stage->runs_on_submitter()) {
        board.warn("slurm dry run: " + t->label + " (computed on the submitting node" +
                   (after.empty() ? ")" : " once " + after + " completed)"));
        ++local;
      } else if (after.empty()) {
        at_once.push_back(t.get());
      } else {
        board.warn("slurm dry run: " + t->label + " (submitted once " + after +
                   " completed, with the tasks of its stage ready then as one array)");
      }
      if (!t->stage->runs_on_submitter()) ++would;
      TaskOutcome out;
      out.kind = TaskOutcome::Kind::Skipped;
      out.message = "dry run: not submitted";
      settle(t->index, out);
    }
    for (const auto& group : group_ready(at_once)) {
      std::string labels;
      for (const Task* t : group) labels += (labels.empty() ? "" : ", ") + t->label;
      board.warn("slurm dry run: " + labels + " (inputs cached: submitted at once" +
                 (group.size() > 1 ? ", as one array of " + std::to_string(group.size()) : "") +
                 ")");
      board.warn("  " + sbatch_command(group, name_of_group(group)));
    }
    board.warn("slurm dry run: " + std::to_string(would) + " job(s) would be submitted, " +
               std::to_string(local) + " task(s) computed on the submitting node; none was");
    return;
  }
  auto sbatch = [&](const std::vector<const Task*>& group, const std::string& job_name,
                    std::string* error) -> std::optional<std::string> {
    if (group.size() > 1) {  // the key list first: a restarted submitter maps elements by it
      std::string keys;
      for (const Task* t : group) keys += t->key + "\n";
      try {
        write_file_atomically(slurm_array_keys_path(cache_root, job_name), keys);
      } catch (const std::exception& e) {
        *error = std::string("cannot write the array's key list: ") + e.what();
        return std::nullopt;
      }
    }
    CommandResult r = run_shell(sbatch_command(group, job_name));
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
    std::vector<const Task*> ready_tasks;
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
        board.warn(t->label + ": not run: " + failed_input->label + " did not complete");
        settle(i, out);
        continue;
      }
      if (!ready) continue;
      if (t->stage->runs_on_submitter()) {
        // Cheap: computed here, through the same code as a local run.
        TaskOutcome out = compute_task(*t, graph, store, options, board, forced.count(i) > 0);
        log_outcome(board, *t, out, options, "on the submitting node, ");
        settle(i, out);
        continue;
      }
      if (submission_broken) {
        TaskOutcome out;
        out.kind = TaskOutcome::Kind::Skipped;
        out.message = "not submitted: " + submission_error;
        settle(i, out);
        continue;
      }
      ready_tasks.push_back(t.get());
    }
    for (auto group : group_ready(ready_tasks)) {
      if (options_.max_jobs > 0) {
        const int room = options_.max_jobs - in_flight;
        if (room <= 0) break;
        if (static_cast<int>(group.size()) > room) group.resize(static_cast<std::size_t>(room));
      }
      const std::string job_name = name_of_group(group);
      std::string error;
      if (auto id = sbatch(group, job_name, &error)) {
        for (std::size_t e = 0; e < group.size(); ++e) {
          Tracked& tr = tracked[group[e]->index];
          tr.job_id = group.size() == 1 ? *id : *id + "_" + std::to_string(e);
          tr.job_name = job_name;
          tr.phase = Phase::Queued;
          ++in_flight;
          board.log(group[e]->label + ": submitted as SLURM job " + tr.job_id + " (" + job_name +
                    ")");
        }
        if (group.size() > 1)
          board.log("slurm: " + std::to_string(group.size()) + " " + group.front()->stage->name() +
                    " tasks as array job " + *id + " (" + job_name + ")");
      } else {
        for (const Task* t : group) {
          TaskOutcome out;
          out.kind = TaskOutcome::Kind::Failed;
          out.message = error;
          board.warn(t->label + ": FAILED: " + error);
          settle(t->index, out);
        }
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
        board.warn("slurm: squeue failed (" + queue_error + "); retrying");
      } else if (Clock::now() - queue_failing_since > std::chrono::minutes(10)) {
        for (std::size_t i = 0; i < n; ++i) {
          if (tracked[i].phase != Phase::Queued && tracked[i].phase != Phase::Running) continue;
          TaskOutcome out;
          out.kind = TaskOutcome::Kind::Failed;
          out.message = "SLURM job " + tracked[i].job_id +
                        ": squeue has failed for 10 minutes: " + queue_error;
          board.warn(tasks[i]->label + ": FAILED: " + out.message);
          settle(i, out);
        }
      }
      continue;
    }
    queue_failing = false;
    const auto by_task = jobs_by_task(*queue, cache_root, tag);

    for (const auto& t : tasks) {
      const std::size_t i = t->index;
      Tracked& tr = tracked[i];
      if (tr.phase != Phase::Queued && tr.phase != Phase::Running) continue;
      std::optional<std::string> state;
      auto [first, last] = by_task.equal_range(t->key.substr(0, 16));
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
      board.warn(t->label + ": FAILED: " + out.message);
      settle(i, out);
    }
  }
}

}  // namespace granudrag::pipeline
