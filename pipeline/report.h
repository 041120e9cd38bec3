// The reproduction report: every number the paper states, beside ours, read
// from the cached artifacts of a configuration -- never typed by hand.
//
// make_report() builds the task graph of a config (TaskGraph::build with no
// targets: every experiment), finds for each number the tasks whose
// artifacts give ours -- the points of the experiments the paper's figures
// draw (fig2_delta, fig2_phi, figA1_three, fig4_yield, stress_fields) and the
// size task at the base point -- and loads them from the store. It runs no
// stage. The one number computed on the spot is e_n: a head-on two-disk
// collision with the DEM engine at the config's contact law and time step
// (milliseconds), and its row says so.
//
// A number whose artifacts are missing gets the verdict "not computed (run
// make paper PROFILE=...)"; a comparison made from some of its points says
// how many were cached. The definitions of "ours" are the report's notes.
//
// Compute time of a row: the sum of `wall_seconds` from the provenance
// sidecars (<stage>/<key>.run.json) over its tasks and every task upstream
// of them, each task counted once however many rows' tasks share it, and the
// thread counts those sidecars record. A search (the yield search) is not in
// the graph with its probes: they are found by replaying the search from the
// cache, as the runner does, and counted with their own upstream. The
// search's own sidecar time includes the probes it ran, so it is left out
// rather than counted twice.
#pragma once

#include <limits>
#include <set>
#include <string>
#include <vector>

#include "io/config.h"
#include "pipeline/graph.h"
#include "pipeline/store.h"

namespace granudrag::pipeline {

// What the artifacts of a set of tasks cost to compute.
struct ComputeCost {
  double wall_seconds = 0.0;  // s, summed over distinct tasks with a sidecar
  std::set<int> threads;      // thread counts the sidecars record
  int tasks = 0;              // distinct tasks whose sidecar was read
  int unrecorded = 0;         // cached tasks without a sidecar (time unknown)
  bool on_the_spot = false;   // computed by the report itself (wall_seconds is its time)
};

// Sums the sidecars of `roots` and of everything upstream of them (each task
// once; a search's probes replayed from the cache, see above).
ComputeCost compute_cost(const std::vector<const Task*>& roots, ArtifactStore& store);

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

struct ReportRow {
  std::string id;        // stable machine name, e.g. "yield.F_Y"
  std::string quantity;  // what is compared, with the paper's symbols
  std::string paper;     // the paper's statement or value, as text
  double paper_value = kNoValue;
  std::string ours;  // our value with its uncertainty, as text
  double ours_value = kNoValue;
  double ours_lo = kNoValue, ours_hi = kNoValue;  // its uncertainty interval
  std::string verdict;  // "agrees", "differs by ...", "not resolved ...", "not computed (...)"
  ComputeCost cost;
  int note = 0;  // 1-based index into Report::notes; 0: none
};

struct Report {
  std::string config_path;  // as given on the command line
  std::string profile;      // full, quick, ci, or "" for another config
  std::vector<ReportRow> rows;
  std::vector<std::string> notes;  // the definitions of "ours", cited as [n]
};

// The `make paper` profile whose config is `config_path` (configs/paper.yaml
// -> full, quick.yaml -> quick, ci.yaml -> ci), else "".
std::string profile_of(const std::string& config_path);

// Builds the report of `config` from the artifacts in `store`. Throws
// io::ConfigError for a config whose experiments name unknown stages.
Report make_report(const io::Config& config, const std::string& config_path, ArtifactStore& store);

// The report as a Markdown table followed by its notes, and as CSV (one row
// per table row: id, quantity, paper, paper_value, ours, ours_value, ours_lo,
// ours_hi, verdict, wall_s, threads, tasks, computed_on_the_spot).
std::string report_markdown(const Report& report);
std::string report_csv(const Report& report);

}  // namespace granudrag::pipeline
