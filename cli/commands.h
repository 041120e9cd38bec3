// The subcommands of `granudrag` beyond run/status/show/report (main.cpp):
// each takes its parsed options and returns the exit code (0 success, 1 a
// failure, 2 a usage or configuration error).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace granudrag::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

// Every configuration key: type, unit, default, allowed range, the stages
// that read it, and its description; as Markdown (docs/parameters.md is
// this output) or as a plain list.
int cmd_params(std::ostream& out, bool markdown);

// Version, git commit (and whether the tree was dirty), compiler, and the
// DEM engine's instruction set, one per line.
int cmd_version(std::ostream& out);

// One row per cached artifact of `stage` in `cache`, with every key it
// depends on (upstream included) and its headline results; rows filtered by
// KEY=VALUE conditions; text, CSV or JSON.
struct TableOptions {
  std::string stage;
  std::string cache;
  std::vector<std::string> where;
  std::string format = "text";  // text, csv, json
};
int cmd_table(std::ostream& out, const TableOptions& options);

// Writes a viewer's file from a cached artifact (docs/data-out.md).
struct ExportOptions {
  std::string artifact;  // path, key or key prefix
  std::string cache;
  std::string format;  // xyz, vtk
  std::string out;     // file or folder
};
int cmd_export(std::ostream& out, const ExportOptions& options);

// The closest of `choices` to `word` by edit distance when it is near
// enough to be a typo (at most a third of its length, at least 1), else "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& choices);

}  // namespace granudrag::cli
