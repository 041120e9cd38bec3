// The `granudrag` command: run, status, show, report, table, export, params
// (and run-task, the hidden job command of `run --executor slurm`).
//
// Exit codes: 0 success; 2 usage or configuration error (nothing ran, nothing
// was written); 1 a task failed (its artifact was not written).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/version.h"
#include "figures/figures.h"
#include "io/artifact_file.h"
#include "model/parameters.h"
#include "pipeline/executor_slurm.h"
#include "pipeline/graph.h"
#include "pipeline/progress.h"
#include "pipeline/report.h"
#include "pipeline/runner.h"
#include "pipeline/store.h"

namespace fs = std::filesystem;
using namespace granudrag;

namespace {

using cli::kExitFailed;
using cli::kExitOk;
using cli::kExitUsage;

struct Common {
  std::string config;
  std::string cache;
  std::string out = "out";
};

struct ExecutorChoice {
  std::string name = "local";
  std::string partition;
  int max_jobs = 0;
  std::vector<std::string> sbatch_args;
  double poll_seconds = 2.0;
  bool dry_run = false;
};

int cmd_run(const Common& c, const std::vector<std::string>& targets, int jobs,
            const std::vector<std::string>& force, int threads, const ExecutorChoice& executor,
            bool quiet) {
  io::Config config = io::load_config(c.config, model::paper_schema());
  for (const auto& f : force)
    if (!pipeline::find_stage(f))
      throw pipeline::UnknownTarget("--force: unknown stage '" + f + "'");
  pipeline::TaskGraph graph = pipeline::TaskGraph::build(config, targets);
  pipeline::ArtifactStore store(pipeline::ArtifactStore::default_root(c.cache));
  pipeline::RunOptions opt;
  opt.jobs = jobs;
  opt.threads = threads > 0 ? threads : static_cast<int>(config.integer("run.threads"));
  opt.force.insert(force.begin(), force.end());
  opt.out_dir = c.out;
  opt.software = cli::software_info();
  std::unique_ptr<pipeline::Executor> exec;
  if (executor.name == "slurm") {
    pipeline::SlurmOptions so;
    so.granudrag = fs::read_symlink("/proc/self/exe");
    so.config = fs::absolute(c.config);
    so.targets = targets;
    so.partition = executor.partition;
    so.max_jobs = executor.max_jobs;
    so.sbatch_args = executor.sbatch_args;
    so.poll_seconds = executor.poll_seconds;
    so.dry_run = executor.dry_run;
    exec = std::make_unique<pipeline::SlurmExecutor>(std::move(so));
  } else {
    if (executor.dry_run)
      throw pipeline::UnknownTarget(
          "--dry-run is for --executor slurm (for a local run, `status` lists what would run)");
    exec = std::make_unique<pipeline::LocalExecutor>();
  }
  pipeline::RunSummary s;
  {
    pipeline::ProgressBoard board(std::cerr, pipeline::ProgressBoard::terminal_is_live());
    board.set_quiet(quiet);
    s = pipeline::run_graph(graph, store, opt, board, *exec);
  }
  std::cout << "granudrag: " << graph.tasks().size() << " task(s): " << s.computed << " computed, "
            << s.cached << " cached";
  if (s.failed) std::cout << ", " << s.failed << " failed";
  if (s.skipped) std::cout << ", " << s.skipped << " skipped";
  std::cout << " (cache " << store.root().string() << ")\n";
  if (!s.exported.empty())
    std::cout << "granudrag: " << s.exported.size() << " file(s) written to " << c.out << "\n";
  if (executor.dry_run) return s.failed == 0 ? kExitOk : kExitFailed;
  if (s.computed == 0 && s.ok()) std::cout << "granudrag: nothing to compute, all up to date\n";
  return s.ok() ? kExitOk : kExitFailed;
}

// One task of the graph of CONFIG (built from the same --target list as
// the submitting run), found by its key, computed into the cache: the job
// command of the SLURM executor. Its inputs must be cached already.
int cmd_run_task(const Common& c, const std::vector<std::string>& targets, const std::string& key,
                 int threads, bool force) {
  io::Config config = io::load_config(c.config, model::paper_schema());
  pipeline::TaskGraph graph = pipeline::TaskGraph::build(config, targets);
  const pipeline::Task* task = nullptr;
  int matches = 0;
  for (const auto& t : graph.tasks())
    if (key.size() >= 16 && t->key.rfind(key, 0) == 0) task = t.get(), ++matches;
  if (matches != 1) {
    std::cerr << "granudrag run-task: " << (matches ? "more than one task" : "no task") << " of "
              << c.config << " has the key " << key
              << (matches ? "" : " (was the config changed after the job was submitted?)") << "\n";
    return kExitUsage;
  }
  pipeline::ArtifactStore store(pipeline::ArtifactStore::default_root(c.cache));
  const char* job = std::getenv("SLURM_JOB_ID");
  std::cerr << "granudrag run-task: " << task->label << " key " << key << " in "
            << store.root().string() << (job ? std::string(", SLURM job ") + job : "") << "\n";
  for (const auto& [name, up] : task->inputs) {
    if (store.check(up->stage->name(), up->key) == pipeline::ArtifactState::Valid) continue;
    std::cerr << "granudrag run-task: " << task->label << ": input " << up->label << " ("
              << up->key.substr(0, 16) << ") is not in the cache\n";
    return kExitFailed;
  }
  pipeline::RunOptions opt;
  opt.threads = threads > 0 ? threads : static_cast<int>(config.integer("run.threads"));
  opt.lock_artifacts = false;  // no flock across hosts: save's rename suffices
  opt.software = cli::software_info();
  pipeline::TaskOutcome out;
  {
    pipeline::ProgressBoard board(std::cerr, false);
    out = pipeline::compute_task(*task, graph, store, opt, board, force);
  }
  switch (out.kind) {
    case pipeline::TaskOutcome::Kind::Cached:
      std::cerr << "granudrag run-task: " << task->label << ": already cached " << out.path.string()
                << "\n";
      return kExitOk;
    case pipeline::TaskOutcome::Kind::Computed:
      std::cerr << "granudrag run-task: " << task->label << ": computed " << out.path.string()
                << " (" << out.seconds << " s)\n";
      return kExitOk;
    default:
      std::cerr << "granudrag run-task: " << task->label << ": FAILED: " << out.message << "\n";
      return kExitFailed;
  }
}

int cmd_status(const Common& c, const std::vector<std::string>& targets, bool as_json) {
  io::Config config = io::load_config(c.config, model::paper_schema());
  pipeline::TaskGraph graph = pipeline::TaskGraph::build(config, targets);
  pipeline::ArtifactStore store(pipeline::ArtifactStore::default_root(c.cache));
  auto statuses = pipeline::graph_status(graph, store);
  int counts[4] = {0, 0, 0, 0};
  if (as_json) {
    nlohmann::json tasks = nlohmann::json::array();
    for (const auto& s : statuses) {
      ++counts[static_cast<int>(s.state)];
      nlohmann::json t = {{"state", pipeline::state_name(s.state)},
                          {"task", s.task->label},
                          {"stage", s.task->stage->name()},
                          {"key", s.task->key},
                          {"reasons", s.reasons}};
      if (s.state == pipeline::TaskStatus::State::Cached) t["path"] = s.path.string();
      tasks.push_back(t);
    }
    nlohmann::json out = {{"cache", store.root().string()},
                          {"tasks", tasks},
                          {"counts",
                           {{"cached", counts[0]},
                            {"missing", counts[1]},
                            {"stale", counts[2]},
                            {"corrupt", counts[3]}}}};
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  for (const auto& s : statuses) {
    ++counts[static_cast<int>(s.state)];
    std::cout << pipeline::state_name(s.state) << "\t" << s.task->label << "\t"
              << s.task->key.substr(0, 16);
    if (s.state == pipeline::TaskStatus::State::Cached) std::cout << "\t" << s.path.string();
    std::cout << "\n";
    for (const auto& r : s.reasons) std::cout << "\t- " << r << "\n";
  }
  std::cout << statuses.size() << " task(s): " << counts[0] << " cached, " << counts[1]
            << " missing, " << counts[2] << " stale, " << counts[3] << " corrupt\n";
  return kExitOk;
}

int cmd_show(const Common& c, const std::string& what, bool as_json) {
  pipeline::ArtifactStore store(pipeline::ArtifactStore::default_root(c.cache));
  auto path = store.find(what);
  if (!path) {
    std::cerr << "granudrag show: no artifact matches '" << what << "' (a path, or a key or "
              << "unique key prefix of at least 6 characters in " << store.root().string() << ")\n";
    return kExitUsage;
  }
  io::ArtifactData data = io::read_artifact_file(path->string());
  auto attr = [&](const char* k) {
    return data.has_attribute(k) ? data.attribute(k) : std::string();
  };
  nlohmann::json manifest = attr(pipeline::kAttrManifest).empty()
                                ? nlohmann::json()
                                : nlohmann::json::parse(attr(pipeline::kAttrManifest));
  nlohmann::json summary = attr(pipeline::kAttrSummary).empty()
                               ? nlohmann::json::object()
                               : nlohmann::json::parse(attr(pipeline::kAttrSummary));
  bool intact =
      data.has_attribute(pipeline::kAttrContentHash) &&
      data.content_hash(pipeline::kAttrContentHash) == data.attribute(pipeline::kAttrContentHash);
  nlohmann::json datasets = nlohmann::json::object();
  for (const auto& [name, d] : data.datasets()) {
    nlohmann::json shape = d.shape;
    datasets[name] = {{"shape", shape}, {"unit", d.unit}, {"description", d.description}};
    if (d.size() == 1 && d.kind != io::Dataset::Kind::Bytes)
      datasets[name]["value"] = d.kind == io::Dataset::Kind::Float64 ? nlohmann::json(d.f64[0])
                                                                     : nlohmann::json(d.i64[0]);
  }
  nlohmann::json out = {{"path", path->string()},
                        {"key", attr(pipeline::kAttrKey)},
                        {"task", attr(pipeline::kAttrTask)},
                        {"content_intact", intact},
                        {"manifest", manifest},
                        {"summary", summary},
                        {"datasets", datasets}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return intact ? kExitOk : kExitFailed;
  }
  std::cout << "artifact  " << path->string() << "\n"
            << "task      " << attr(pipeline::kAttrTask) << "\n"
            << "key       " << attr(pipeline::kAttrKey) << "\n"
            << "content   " << (intact ? "intact (SHA-256 matches)" : "DAMAGED") << "\n";
  if (manifest.is_object()) {
    std::cout << "stage     " << manifest["stage"].get<std::string>() << " v" << manifest["version"]
              << "\n";
    std::cout << "params\n";
    for (const auto& [k, v] : manifest["params"].items())
      std::cout << "  " << k << " = " << v.dump() << "\n";
    if (!manifest["upstream"].empty()) {
      std::cout << "upstream\n";
      for (const auto& [k, v] : manifest["upstream"].items())
        std::cout << "  " << k << " = " << v.get<std::string>() << "\n";
    }
  }
  std::cout << "summary\n";
  for (const auto& [k, v] : summary.items()) std::cout << "  " << k << " = " << v.dump() << "\n";
  std::cout << "datasets\n";
  for (const auto& [name, d] : data.datasets()) {
    std::cout << "  " << name << " [";
    for (std::size_t i = 0; i < d.shape.size(); ++i) std::cout << (i ? "x" : "") << d.shape[i];
    std::cout << "] " << d.unit << "  " << d.description << "\n";
  }
  return intact ? kExitOk : kExitFailed;
}

// Writes <out>/reproduction.md and <out>/reproduction.csv from the cached
// artifacts of the config; runs no stage (pipeline/report.h).
int cmd_report(const Common& c, const std::vector<std::string>& only) {
  io::Config config = io::load_config(c.config, model::paper_schema());
  pipeline::ArtifactStore store(pipeline::ArtifactStore::default_root(c.cache));
  pipeline::Report report = pipeline::make_report(config, c.config, store);
  if (!only.empty()) {
    // One number (or a family: an id prefix such as "yield.ratio") on stdout.
    int shown = 0;
    for (const auto& r : report.rows)
      for (const auto& id : only)
        if (r.id.rfind(id, 0) == 0) {
          std::cout << r.id << ": " << r.quantity << "\n  paper:   " << r.paper
                    << "\n  ours:    " << (r.ours.empty() ? "-" : r.ours)
                    << "\n  verdict: " << r.verdict << "\n";
          ++shown;
          break;
        }
    if (shown == 0) {
      std::cerr << "granudrag: no number matches";
      for (const auto& id : only) std::cerr << " '" << id << "'";
      std::cerr << "; the numbers are:";
      for (const auto& r : report.rows) std::cerr << " " << r.id;
      std::cerr << "\n";
      return kExitUsage;
    }
    return kExitOk;
  }
  const fs::path out(c.out);
  fs::create_directories(out);
  pipeline::write_file_atomically(out / "reproduction.md", pipeline::report_markdown(report));
  pipeline::write_file_atomically(out / "reproduction.csv", pipeline::report_csv(report));
  int not_computed = 0;
  for (const auto& r : report.rows) not_computed += r.verdict.rfind("not computed", 0) == 0;
  std::cout << "granudrag: " << report.rows.size() << " number(s), " << not_computed
            << " not computed (cache " << store.root().string()
            << "): " << (out / "reproduction.md").string() << ", "
            << (out / "reproduction.csv").string() << "\n";
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  figures::register_figures();
  CLI::App app{"granudrag: drag of intruders in a 2D granular bed, from DEM to figures"};
  app.require_subcommand(0, 1);
  bool show_version = false;
  app.add_flag("--version", show_version,
               "print the version, git commit, compiler and engine instruction set");
  Common common;

  auto* run =
      app.add_subcommand("run", "compute the targets of a config (cached stages are skipped)");
  std::vector<std::string> targets, force;
  int jobs = 1, threads = 0;
  run->add_option("config", common.config, "configuration file (YAML)")->required();
  run->add_option("--target", targets,
                  "stage or experiment to compute (repeatable; default: the config's targets: "
                  "list, else every experiment and figure)");
  run->add_option("--jobs,-j", jobs, "independent tasks run at once")->check(CLI::Range(1, 256));
  run->add_option("--threads", threads, "threads per task (overrides run.threads)")
      ->check(CLI::Range(1, 256));
  run->add_option("--force", force, "recompute this stage and everything below it (repeatable)");
  run->add_option("--cache", common.cache, "cache folder (default $GRANUDRAG_CACHE or ./cache)");
  run->add_option("--out", common.out, "folder for figures and their data tables (default ./out)");
  bool quiet = false;
  run->add_flag("--quiet,-q", quiet,
                "no progress and no per-task lines: only failures, warnings and the summary");
  ExecutorChoice executor;
  run->add_option("--executor", executor.name,
                  "where tasks compute: local (threads, default) or slurm (one job per task)")
      ->check(CLI::IsMember({"local", "slurm"}));
  run->add_option("--partition", executor.partition, "slurm: the partition to submit to");
  run->add_option("--max-jobs", executor.max_jobs,
                  "slurm: jobs queued or running at once (default: no limit)")
      ->check(CLI::Range(1, 100000));
  run->add_option("--sbatch-arg", executor.sbatch_args,
                  "slurm: an argument passed to sbatch as it is, e.g. --sbatch-arg=--time=2:00:00 "
                  "(repeatable)");
  run->add_flag("--dry-run", executor.dry_run,
                "slurm: print the sbatch command of every task that would be submitted, and "
                "submit nothing");
  run->add_option("--poll-interval", executor.poll_seconds,
                  "slurm: seconds between squeue calls (default 2)")
      ->check(CLI::Range(0.05, 600.0));

  auto* run_task = app.add_subcommand("run-task", "compute one task whose inputs are cached");
  run_task->group("");  // internal: the job command of --executor slurm
  std::string task_key;
  bool task_force = false;
  run_task->add_option("config", common.config, "configuration file (YAML)")->required();
  run_task->add_option("--key", task_key, "the task's key (or its first 16 or more hex digits)")
      ->required();
  run_task->add_option("--target", targets, "the --target list of the submitting run");
  run_task->add_option("--threads", threads, "threads in the task")->check(CLI::Range(1, 256));
  run_task->add_option("--cache", common.cache, "cache folder");
  run_task->add_flag("--force", task_force, "recompute even if cached");

  auto* status =
      app.add_subcommand("status", "list every task as cached, missing, stale or corrupt, and why");
  status->add_option("config", common.config, "configuration file (YAML)")->required();
  status->add_option("--target", targets,
                     "stage or experiment to report (repeatable; default: as run)");
  status->add_option("--cache", common.cache, "cache folder (default $GRANUDRAG_CACHE or ./cache)");
  bool status_json = false;
  status->add_flag("--json", status_json, "machine-readable output");

  auto* show =
      app.add_subcommand("show", "print the manifest and headline results of one artifact");
  std::string artifact;
  bool as_json = false;
  show->add_option("artifact", artifact, "artifact path, or key / key prefix")->required();
  show->add_flag("--json", as_json, "machine-readable output");
  show->add_option("--cache", common.cache, "cache folder (default $GRANUDRAG_CACHE or ./cache)");

  auto* report = app.add_subcommand(
      "report", "write the paper's numbers beside ours, read from the cache (runs no stage)");
  report->add_option("config", common.config, "configuration file (YAML)")->required();
  report->add_option("--cache", common.cache, "cache folder (default $GRANUDRAG_CACHE or ./cache)");
  report->add_option("--out", common.out,
                     "folder for reproduction.md and reproduction.csv (default ./out)");
  std::vector<std::string> report_only;
  report->add_option("--only", report_only,
                     "print only the numbers whose id starts with this (e.g. yield.F_Y; "
                     "repeatable) instead of writing the files");

  auto* table = app.add_subcommand(
      "table", "one row per cached artifact of a stage: its keys (upstream included) and results");
  cli::TableOptions table_opt;
  table->add_option("stage", table_opt.stage, "stage name (e.g. steady, yield, fit)")->required();
  table->add_option("--where", table_opt.where,
                    "keep rows where KEY=VALUE (repeatable; numbers compared by value)");
  bool table_csv = false, table_json = false;
  table->add_flag("--csv", table_csv, "CSV with a header row (pandas.read_csv)");
  table->add_flag("--json", table_json, "a JSON array of objects");
  table->add_option("--cache", table_opt.cache,
                    "cache folder (default $GRANUDRAG_CACHE or ./cache)");

  auto* exporter = app.add_subcommand(
      "export", "write a cached artifact as a file OVITO, ASE, ParaView or meshio reads");
  cli::ExportOptions export_opt;
  exporter->add_option("artifact", export_opt.artifact, "artifact path, or key / key prefix")
      ->required();
  exporter
      ->add_option("--format", export_opt.format,
                   "xyz: extended XYZ of the particles; vtk: the contact network or the stress "
                   "grids")
      ->required()
      ->check(CLI::IsMember({"xyz", "vtk"}));
  exporter->add_option("--out", export_opt.out,
                       "file to write (default <stage>-<key16>.xyz or .vtk here)");
  exporter->add_option("--cache", export_opt.cache,
                       "cache folder (default $GRANUDRAG_CACHE or ./cache)");

  auto* params = app.add_subcommand(
      "params", "every configuration key: type, unit, default, range, stages, description");
  bool params_markdown = false;
  params->add_flag("--markdown", params_markdown, "as docs/parameters.md");

  // A mistyped subcommand: name the nearest one.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      if (!sub->get_group().empty()) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end() &&
        std::string(argv[1]) != "run-task") {
      const std::string near = cli::did_you_mean(argv[1], names);
      std::cerr << "granudrag: unknown command '" << argv[1] << "'"
                << (near.empty() ? "" : "; did you mean '" + near + "'?") << " (commands:";
      for (const auto& n : names) std::cerr << " " << n;
      std::cerr << ")\n";
      return kExitUsage;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }

  try {
    if (run->parsed()) return cmd_run(common, targets, jobs, force, threads, executor, quiet);
    if (run_task->parsed()) return cmd_run_task(common, targets, task_key, threads, task_force);
    if (show_version) return cli::cmd_version(std::cout);
    if (status->parsed()) return cmd_status(common, targets, status_json);
    if (table->parsed()) {
      table_opt.format = table_json ? "json" : table_csv ? "csv" : "text";
      return cli::cmd_table(std::cout, table_opt);
    }
    if (exporter->parsed()) return cli::cmd_export(std::cout, export_opt);
    if (params->parsed()) return cli::cmd_params(std::cout, params_markdown);
    if (show->parsed()) return cmd_show(common, artifact, as_json);
    if (report->parsed()) return cmd_report(common, report_only);
    std::cerr << app.help();
  } catch (const io::ConfigError& e) {
    std::cerr << "granudrag: configuration error:\n" << e.what() << "\n";
    return kExitUsage;
  } catch (const pipeline::UnknownTarget& e) {
    std::cerr << "granudrag: " << e.what() << "\n";
    return kExitUsage;
  } catch (const io::ArtifactFileError& e) {
    std::cerr << "granudrag: " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::filesystem::filesystem_error& e) {
    // Outside any task: a folder or file named on the command line (the
    // cache, the output folder, the config) that cannot be used.
    std::cerr << "granudrag: cannot use '" << e.path1().string() << "': " << e.code().message()
              << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "granudrag: error: " << e.what() << "\n";
    return kExitFailed;
  }
  return kExitUsage;
}
