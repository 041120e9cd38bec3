#include "pipeline/runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <deque>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "pipeline/executor.h"

namespace granudrag::pipeline {

namespace {

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::string hostname() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

// Runs a search stage: each probe is a task of a small graph of its own
// (its upstream is normally cached), run through the same store.
StageResult run_search(const SearchStage& search, const Task& t, const TaskGraph& graph,
                       const std::map<std::string, const io::ArtifactData*>& inputs,
                       ArtifactStore& store, const RunOptions& options, ProgressBoard& board) {
  const Stage* probe_stage = graph.resolver()(search.probe_stage());
  if (!probe_stage) throw std::logic_error("search " + t.label + ": unknown probe stage");
  auto progress = board.start(t.label);
  StageContext ctx(search, t.config, inputs, *progress, options.threads);
  ctx.set_input_names(t.input_order);
  std::deque<io::ArtifactData> probe_data;
  std::vector<Probe> probes;
  while (auto next = search.next_probe(ctx)) {
    io::Config pc = t.config.with(*next, t.label + " probe");
    TaskGraph sub(graph.resolver());
    if (graph.base()) sub.set_base(*graph.base());
    Task& pt = sub.add(*probe_stage, pc);
    RunOptions sub_options = options;
    sub_options.jobs = 1;
    sub_options.force.clear();
    sub_options.log_cached = false;
    sub_options.overall_status = false;  // the outer run's line stays
    RunSummary s = run_graph(sub, store, sub_options, board);
    if (!s.ok()) {
      std::string why;
      for (const auto& o : s.outcomes)
        if (o.kind == TaskOutcome::Kind::Failed) why = o.message;
      throw std::runtime_error("probe " + pt.label + " failed: " + why);
    }
    auto data =
        store.load(probe_stage->name(), pt.key, [&](const std::string& w) { board.warn(w); });
    if (!data) throw std::runtime_error("probe " + pt.label + " vanished from the cache");
    probe_data.push_back(std::move(*data));
    probes.push_back(Probe{*next, pt.key, &probe_data.back()});
    ctx.set_probes(probes);
  }
  return search.run(ctx);
}

// The key of the cached artifact a task of a stage with extendable_keys()
// may continue: same stage, version and upstream keys, every parameter equal
// except the extendable ones, which are no larger (the first strictly
// smaller); among those the one with the largest first extendable value.
// Only the artifacts' attributes are read; the caller loads (and verifies)
// the one chosen.
std::optional<std::string> extendable_artifact(const Task& t, const ArtifactStore& store) {
  const std::vector<std::string> keys = t.stage->extendable_keys();
  if (keys.empty()) return std::nullopt;
  std::optional<std::string> best;
  double best_value = -std::numeric_limits<double>::infinity();
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(store.root() / t.stage->name(), ec)) {
    if (e.path().extension() != ".h5") continue;
    Manifest m;
    try {
      const auto attrs = io::read_artifact_attributes(e.path().string());
      const auto it = attrs.find(kAttrManifest);
      if (it == attrs.end()) continue;
      m = Manifest::parse(it->second);
    } catch (const std::exception&) {
      continue;  // damaged or being written: not a candidate
    }
    if (m.stage != t.manifest.stage || m.version != t.manifest.version ||
        m.upstream != t.manifest.upstream || m.params.size() != t.manifest.params.size())
      continue;
    bool same = true;
    for (const auto& [k, v] : t.manifest.params) {
      const auto it = m.params.find(k);
      if (it == m.params.end()) {
        same = false;
        break;
      }
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) {
        same = same && it->second == v;
      } else {
        const double* mine = std::get_if<double>(&v);
        const double* theirs = std::get_if<double>(&it->second);
        same = same && mine && theirs && (k == keys.front() ? *theirs < *mine : *theirs <= *mine);
      }
      if (!same) break;
    }
    if (!same) continue;
    const double value = std::get<double>(m.params.at(keys.front()));
    if (value > best_value) {
      best_value = value;
      best = e.path().stem().string();
    }
  }
  return best;
}

}  // namespace

std::set<std::size_t> forced_tasks(const TaskGraph& g, const std::set<std::string>& force) {
  std::set<std::size_t> out;
  for (const auto& t : g.tasks()) {  // dependency order: upstream first
    bool f = force.count(t->stage->name()) > 0;
    for (const auto& [name, up] : t->inputs) f = f || out.count(up->index);
    if (f) out.insert(t->index);
  }
  return out;
}

TaskOutcome compute_task(const Task& t, const TaskGraph& graph, ArtifactStore& store,
                         const RunOptions& options, ProgressBoard& board, bool forced) {
  TaskOutcome out;
  auto t0 = std::chrono::steady_clock::now();
  const std::string& stage = t.stage->name();
  auto warn = [&](const std::string& w) { board.warn(w); };
  try {
    // A cached artifact needs no lock: reading a complete cache works on a
    // read-only file system (a published cache, a shared folder). Only a
    // task that must compute takes the lock, and then looks again, since
    // another process may have written it meanwhile.
    if (!forced && store.check(stage, t.key) == ArtifactState::Valid) {
      out.kind = TaskOutcome::Kind::Cached;
      out.path = store.path_for(stage, t.key);
      out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return out;
    }
    ArtifactLock lock;
    if (options.lock_artifacts) lock = store.lock(stage, t.key);
    if (!forced) {
      auto cached = store.load(stage, t.key, warn);
      if (cached) {
        out.kind = TaskOutcome::Kind::Cached;
        out.path = store.path_for(stage, t.key);
        return out;
      }
    }
    std::map<std::string, io::ArtifactData> loaded;
    std::map<std::string, const io::ArtifactData*> inputs;
    for (const auto& [name, up] : t.inputs) {
      auto data = store.load(up->stage->name(), up->key, warn);
      if (!data) {
        // Removed (or damaged and removed) since it was made or found: make
        // it again rather than fail everything below it.
        board.warn(t.label + ": input " + up->label + " vanished from the cache; recomputing it");
        const TaskOutcome again = compute_task(*up, graph, store, options, board, false);
        if (again.kind == TaskOutcome::Kind::Failed)
          throw std::runtime_error(
              "input " + up->label + " (" + up->key.substr(0, 12) +
              ") vanished from the cache and could not be recomputed: " + again.message);
        data = store.load(up->stage->name(), up->key, warn);
        if (!data)
          throw std::runtime_error("input " + up->label + " (" + up->key.substr(0, 12) +
                                   ") vanished from the cache twice");
      }
      loaded.emplace(name, std::move(*data));
    }
    for (auto& [name, d] : loaded) inputs[name] = &d;
    StageResult result;
    std::string extended_from;
    if (const auto* search = dynamic_cast<const SearchStage*>(t.stage)) {
      result = run_search(*search, t, graph, inputs, store, options, board);
    } else {
      std::optional<io::ArtifactData> shorter;
      if (const auto key = extendable_artifact(t, store)) {
        shorter = store.load(stage, *key, warn);
        if (shorter) extended_from = *key;
      }
      auto progress = board.start(t.label);
      StageContext ctx(*t.stage, t.config, inputs, *progress, options.threads);
      ctx.set_input_names(t.input_order);
      if (shorter) ctx.set_extend_from(&*shorter);
      result = t.stage->run(ctx);
      if (shorter && !result.extended) extended_from.clear();
    }
    result.data.set_attribute(kAttrSummary, result.summary.dump());
    Provenance prov;
    prov.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    prov.threads = options.threads;
    prov.finished_utc = utc_now();
    prov.host = hostname();
    prov.extended_from = extended_from;
    prov.software = options.software;
    if (!extended_from.empty()) board.log(t.label + ": continued " + extended_from.substr(0, 12));
    if (options.lock_artifacts) {
      out.path = store.save(t.manifest, t.label, std::move(result.data), prov);
    } else {
      // Without the lock another process may write the same key at the same
      // time. Each writer renames its own temporary file into place and the
      // bytes are identical, so the artifact is never damaged; but a writer
      // removes the temporaries it finds of its key, which can make the
      // other's rename fail. That writer tries again, unless the artifact
      // has appeared meanwhile.
      for (int attempt = 1;; ++attempt) {
        try {
          out.path = store.save(t.manifest, t.label, result.data, prov);
          break;
        } catch (const std::exception& e) {
          if (store.check(stage, t.key) == ArtifactState::Valid) {
            out.path = store.path_for(stage, t.key);
            board.log(t.label + ": written by a concurrent writer (" + e.what() + ")");
            break;
          }
          if (attempt == 3) throw;
          std::this_thread::sleep_for(std::chrono::milliseconds(200 * attempt));
        }
      }
    }
    out.kind = TaskOutcome::Kind::Computed;
  } catch (const std::exception& e) {
    out.kind = TaskOutcome::Kind::Failed;
    out.message = e.what();
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void log_outcome(ProgressBoard& board, const Task& task, const TaskOutcome& out,
                 const RunOptions& options, const std::string& where) {
  switch (out.kind) {
    case TaskOutcome::Kind::Cached:
      if (options.log_cached) board.log(task.label + ": cached  " + out.path.string());
      break;
    case TaskOutcome::Kind::Computed: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.2f s)", out.seconds);
      board.log(task.label + ": computed " + out.path.string() + " (" + where + buf);
      break;
    }
    case TaskOutcome::Kind::Failed:
      board.warn(task.label + ": FAILED: " + out.message);
      break;
    case TaskOutcome::Kind::Skipped:
      break;
  }
}

void LocalExecutor::execute(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                            ProgressBoard& board, std::vector<TaskOutcome>& outcomes) {
  const auto& tasks = graph.tasks();
  const std::size_t n = tasks.size();
  const std::set<std::size_t> forced = forced_tasks(graph, options.force);

  std::mutex mu;
  std::condition_variable cv;
  std::vector<int> waiting(n, 0);
  std::vector<bool> started(n, false), finished(n, false), blocked(n, false);
  for (const auto& t : tasks) waiting[t->index] = static_cast<int>(t->inputs.size());
  std::size_t done_count = 0;

  // The overall line: counts, and an ETA from the computed tasks' times so
  // far (per stage; a task whose file exists is taken as cached), spread
  // over the jobs. Unknown until a task has been computed.
  const auto t_start = std::chrono::steady_clock::now();
  std::vector<bool> file_exists(n, false);
  for (std::size_t i = 0; i < n; ++i)
    file_exists[i] =
        std::filesystem::exists(store.path_for(tasks[i]->stage->name(), tasks[i]->key));
  std::map<std::string, std::pair<double, int>> stage_seconds;  // sum, count of computed
  double all_seconds = 0;
  int all_computed = 0;
  std::size_t n_cached = 0, n_computed = 0, n_failed = 0, n_running = 0;
  const int jobs_used =
      std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(n, 1))));
  auto update_status = [&] {  // under mu
    if (!options.overall_status) return;
    double eta = -1;
    if (all_computed > 0) {
      double left = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (finished[i] || file_exists[i]) continue;
        auto it = stage_seconds.find(tasks[i]->stage->name());
        left += it != stage_seconds.end() ? it->second.first / it->second.second
                                          : all_seconds / all_computed;
      }
      eta = left / jobs_used;
    }
    board.set_status(
        overall_progress_line(done_count, n, n_cached, n_computed, n_failed, n_running, eta));
  };

  auto worker = [&] {
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      std::optional<std::size_t> next;
      for (std::size_t i = 0; i < n; ++i) {
        if (started[i]) continue;
        if (blocked[i]) {  // an upstream failed: skip without running
          started[i] = finished[i] = true;
          outcomes[i].kind = TaskOutcome::Kind::Skipped;
          outcomes[i].message = "an upstream task failed";
          ++done_count;
          for (Task* d : tasks[i]->dependents) blocked[d->index] = true;
          continue;
        }
        if (waiting[i] == 0) {
          next = i;
          break;
        }
      }
      if (!next) {
        if (done_count == n) break;
        cv.wait(lock);
        continue;
      }
      std::size_t i = *next;
      started[i] = true;
      ++n_running;
      lock.unlock();
      TaskOutcome out = compute_task(*tasks[i], graph, store, options, board, forced.count(i) > 0);
      const Task& t = *tasks[i];
      log_outcome(board, t, out, options);
      lock.lock();
      outcomes[i] = out;
      finished[i] = true;
      ++done_count;
      --n_running;
      if (out.kind == TaskOutcome::Kind::Cached) ++n_cached;
      if (out.kind == TaskOutcome::Kind::Failed) ++n_failed;
      if (out.kind == TaskOutcome::Kind::Computed) {
        ++n_computed;
        auto& [sum, count] = stage_seconds[t.stage->name()];
        sum += out.seconds;
        ++count;
        all_seconds += out.seconds;
        ++all_computed;
      }
      update_status();
      for (Task* d : t.dependents) {
        --waiting[d->index];
        if (out.kind == TaskOutcome::Kind::Failed) blocked[d->index] = true;
      }
      cv.notify_all();
    }
    cv.notify_all();
  };

  int jobs =
      std::max(1, std::min<int>(options.jobs, static_cast<int>(std::max<std::size_t>(n, 1))));
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (options.overall_status)
    board.set_status(overall_progress_line(done_count, n, n_cached, n_computed, n_failed, 0, -1) +
                     " in " + format_duration(wall));
}

RunSummary run_graph(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                     ProgressBoard& board) {
  LocalExecutor local;
  return run_graph(graph, store, options, board, local);
}

RunSummary run_graph(const TaskGraph& graph, ArtifactStore& store, const RunOptions& options,
                     ProgressBoard& board, Executor& executor) {
  const auto& tasks = graph.tasks();
  RunSummary summary;
  summary.outcomes.resize(tasks.size());
  executor.execute(graph, store, options, board, summary.outcomes);

  if (!options.out_dir.empty()) {
    for (const auto& t : tasks) {
      const TaskOutcome& o = summary.outcomes[t->index];
      if (!t->stage->has_exports()) continue;
      if (o.kind != TaskOutcome::Kind::Cached && o.kind != TaskOutcome::Kind::Computed) continue;
      auto data =
          store.load(t->stage->name(), t->key, [&](const std::string& w) { board.warn(w); });
      if (!data) continue;
      for (const auto& f : t->stage->exports(*data)) {
        std::filesystem::path p = options.out_dir / f.name;
        write_file_atomically(p, std::string(f.contents.begin(), f.contents.end()));
        summary.exported.push_back(p);
      }
    }
  }

  for (const auto& o : summary.outcomes) {
    switch (o.kind) {
      case TaskOutcome::Kind::Cached:
        ++summary.cached;
        break;
      case TaskOutcome::Kind::Computed:
        ++summary.computed;
        break;
      case TaskOutcome::Kind::Failed:
        ++summary.failed;
        break;
      case TaskOutcome::Kind::Skipped:
        ++summary.skipped;
        break;
    }
  }
  return summary;
}

const char* state_name(TaskStatus::State s) {
  switch (s) {
    case TaskStatus::State::Cached:
      return "cached";
    case TaskStatus::State::Missing:
      return "missing";
    case TaskStatus::State::Stale:
      return "stale";
    case TaskStatus::State::Corrupt:
      return "corrupt";
  }
  return "?";
}

std::vector<TaskStatus> graph_status(const TaskGraph& graph, const ArtifactStore& store) {
  std::vector<TaskStatus> out;
  for (const auto& t : graph.tasks()) {
    TaskStatus s;
    s.task = t.get();
    s.path = store.path_for(t->stage->name(), t->key);
    std::string problem;
    switch (store.check(t->stage->name(), t->key, &problem)) {
      case ArtifactState::Valid:
        s.state = TaskStatus::State::Cached;
        break;
      case ArtifactState::Corrupt:
        s.state = TaskStatus::State::Corrupt;
        s.reasons.push_back(problem + "; will be recomputed");
        break;
      case ArtifactState::Missing: {
        auto last = store.last_manifest(t->stage->name(), t->label);
        if (last && last->key() != t->key) {
          s.state = TaskStatus::State::Stale;
          s.reasons = manifest_differences(*last, t->manifest);
          if (s.reasons.empty()) s.reasons.push_back("manifest changed");
        } else {
          s.state = TaskStatus::State::Missing;
          s.reasons.push_back(last ? "artifact deleted" : "never computed");
        }
        break;
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace granudrag::pipeline
