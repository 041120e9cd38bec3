// `granudrag table STAGE [--where KEY=VALUE ...] [--csv | --json]`: one row
// per cached artifact of STAGE, so that a notebook opens a whole data set
// in one line (pandas.read_csv). A row holds the artifact's key and task,
// every key it depends on, its own and its upstream chain's (walked through
// the upstream keys of the manifests; a key kept out of the manifests at
// its default shows that default), and its headline results with their
// errors (the summary every stage stores). Only artifacts of the stage's
// current version are listed; older ones are counted on stderr. Only the
// files' root attributes are read (io::read_artifact_attributes, verified
// like a whole read), and nothing in the cache changes: a damaged file is
// reported and left out.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "cli/commands.h"
#include "io/artifact_file.h"
#include "io/config.h"
#include "model/parameters.h"
#include "pipeline/stage.h"
#include "pipeline/store.h"

namespace fs = std::filesystem;

namespace granudrag::cli {

namespace {

struct Row {
  std::map<std::string, nlohmann::json> cells;
};

// Every key `stage` and its upstream stages read.
std::set<std::string> chain_keys(const pipeline::Stage& stage) {
  std::set<std::string> keys;
  std::vector<const pipeline::Stage*> todo = {&stage};
  std::set<const pipeline::Stage*> seen;
  while (!todo.empty()) {
    const pipeline::Stage* s = todo.back();
    todo.pop_back();
    if (!seen.insert(s).second) continue;
    for (const auto& k : s->keys()) keys.insert(k);
    for (const auto& up : s->upstream())
      if (const pipeline::Stage* u = pipeline::find_stage(up)) todo.push_back(u);
  }
  return keys;
}

nlohmann::json default_json(const io::ParamSpec& spec) {
  return nlohmann::json::parse(io::canonical_text(spec.default_value));
}

// The text a --where value is compared with: numbers by value, strings
// without quotes.
bool matches(const nlohmann::json& cell, const std::string& wanted) {
  if (cell.is_number()) {
    char* end = nullptr;
    const double w = std::strtod(wanted.c_str(), &end);
    return end && *end == '\0' && end != wanted.c_str() && cell.get<double>() == w;
  }
  if (cell.is_string()) return cell.get<std::string>() == wanted;
  return cell.dump() == wanted;
}

std::string csv_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

int cmd_table(std::ostream& out, const TableOptions& o) {
  const pipeline::Stage* stage = pipeline::find_stage(o.stage);
  if (!stage) {
    std::vector<std::string> names;
    for (const pipeline::Stage* s : pipeline::all_stages()) names.push_back(s->name());
    const std::string near = did_you_mean(o.stage, names);
    std::cerr << "granudrag table: unknown stage '" << o.stage << "'"
              << (near.empty() ? "" : "; did you mean '" + near + "'?") << "\n";
    return kExitUsage;
  }
  std::vector<std::pair<std::string, std::string>> where;
  for (const auto& w : o.where) {
    const auto eq = w.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "granudrag table: --where '" << w << "' is not KEY=VALUE\n";
      return kExitUsage;
    }
    where.emplace_back(w.substr(0, eq), w.substr(eq + 1));
  }
  const io::Schema& schema = model::paper_schema();
  const std::set<std::string> keys = chain_keys(*stage);
  for (const auto& [k, v] : where)
    if (!keys.count(k) && k != "key" && k != "task") {
      // A result column is fine too; only a misspelt parameter is caught here.
      if (schema.find(k) || k.find('.') == std::string::npos) continue;
      std::string near = schema.nearest_key(k);
      std::cerr << "granudrag table: --where " << k << ": not a key " << o.stage << " depends on"
                << (near.empty() ? "" : " (did you mean " + near + "?)") << "\n";
      return kExitUsage;
    }

  pipeline::ArtifactStore store(pipeline::ArtifactStore::default_root(o.cache));
  // The root attributes of an artifact file; none (reported) when it cannot
  // be read or fails its checksum.
  auto attributes_of = [](const fs::path& path) {
    try {
      return io::read_artifact_attributes(path.string());
    } catch (const io::ArtifactFileError& e) {
      std::cerr << "granudrag table: " << e.what() << " (left out)\n";
      return std::map<std::string, std::string>();
    }
  };
  auto json_attribute = [](const std::map<std::string, std::string>& a, const char* name) {
    auto it = a.find(name);
    return it == a.end() ? nlohmann::json() : nlohmann::json::parse(it->second);
  };
  std::map<std::string, nlohmann::json> manifests;  // key -> manifest, upstream walks
  auto manifest_of = [&](const std::string& key) -> nlohmann::json {
    if (auto it = manifests.find(key); it != manifests.end()) return it->second;
    nlohmann::json m;
    if (auto path = store.find(key))
      m = json_attribute(attributes_of(*path), pipeline::kAttrManifest);
    return manifests[key] = m;
  };

  std::vector<Row> rows;
  std::set<std::string> result_columns;
  int older = 0;
  const fs::path dir = store.root() / o.stage;
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".h5") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const std::string key = f.stem().string();
    const std::map<std::string, std::string> attrs = attributes_of(f);
    const nlohmann::json m = json_attribute(attrs, pipeline::kAttrManifest);
    if (!m.is_object()) continue;
    if (m.value("version", -1) != stage->version()) {
      ++older;
      continue;
    }
    Row r;
    r.cells["key"] = key.substr(0, 16);
    r.cells["task"] = attrs.count(pipeline::kAttrTask) ? attrs.at(pipeline::kAttrTask) : "";
    // The params of the artifact, then its upstream chain's (a key set at
    // two different values upstream, as a figure's sweep points are, is
    // left empty: it is not one value of this row).
    std::map<std::string, nlohmann::json> params;
    std::set<std::string> varies;
    for (const auto& [k, v] : m["params"].items()) params[k] = v;
    std::set<std::string> own;
    for (const auto& [k, v] : params) own.insert(k);
    std::vector<std::string> todo;
    for (const auto& [name, up] : m["upstream"].items())
      if (up.is_string()) todo.push_back(up.get<std::string>());
    std::set<std::string> visited;
    while (!todo.empty()) {
      const std::string up = todo.back();
      todo.pop_back();
      if (!visited.insert(up).second) continue;
      const nlohmann::json um = manifest_of(up);
      if (!um.is_object()) continue;
      for (const auto& [k, v] : um["params"].items()) {
        if (own.count(k)) continue;
        auto it = params.find(k);
        if (it == params.end())
          params[k] = v;
        else if (it->second != v)
          varies.insert(k);
      }
      for (const auto& [name, u] : um["upstream"].items())
        if (u.is_string()) todo.push_back(u.get<std::string>());
    }
    for (const auto& k : keys) {
      if (varies.count(k)) continue;
      if (auto it = params.find(k); it != params.end())
        r.cells[k] = it->second;
      else if (const io::ParamSpec* spec = schema.find(k))
        r.cells[k] = default_json(*spec);
    }
    const nlohmann::json summary = json_attribute(attrs, pipeline::kAttrSummary);
    if (summary.is_object())
      for (const auto& [k, v] : summary.items())
        if (!v.is_object() && !v.is_array()) {
          r.cells[k] = v;
          result_columns.insert(k);
        }
    bool keep = true;
    for (const auto& [k, v] : where) {
      auto it = r.cells.find(k);
      keep = keep && it != r.cells.end() && matches(it->second, v);
    }
    if (keep) rows.push_back(std::move(r));
  }
  if (older)
    std::cerr << "granudrag table: " << older << " artifact(s) of older versions of " << o.stage
              << " left out\n";

  std::vector<std::string> columns = {"key", "task"};
  for (const auto& k : keys) columns.push_back(k);
  for (const auto& k : result_columns)
    if (!keys.count(k)) columns.push_back(k);

  if (o.format == "json") {
    nlohmann::json all = nlohmann::json::array();
    for (const Row& r : rows) {
      nlohmann::json obj = nlohmann::json::object();
      for (const auto& c : columns) obj[c] = r.cells.count(c) ? r.cells.at(c) : nlohmann::json();
      all.push_back(obj);
    }
    out << all.dump(2) << "\n";
    return kExitOk;
  }
  if (o.format == "csv") {
    for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << csv_cell(columns[i]);
    out << "\n";
    for (const Row& r : rows) {
      for (std::size_t i = 0; i < columns.size(); ++i)
        out << (i ? "," : "")
            << (r.cells.count(columns[i]) ? csv_cell(r.cells.at(columns[i])) : "");
      out << "\n";
    }
    return kExitOk;
  }
  // Text: one block per row, the columns that differ between rows first.
  std::set<std::string> differing;
  for (const auto& c : columns)
    for (const Row& r : rows)
      if (!rows.empty() && (r.cells.count(c) ? r.cells.at(c) : nlohmann::json()) !=
                               (rows[0].cells.count(c) ? rows[0].cells.at(c) : nlohmann::json()))
        differing.insert(c);
  out << rows.size() << " artifact(s) of " << o.stage << " in " << store.root().string() << "\n";
  if (!rows.empty()) {
    out << "the same in every row:";
    for (const auto& c : columns)
      if (!differing.count(c) && c != "key" && rows[0].cells.count(c))
        out << " " << c << "=" << csv_cell(rows[0].cells.at(c));
    out << "\n";
  }
  for (const Row& r : rows) {
    out << r.cells.at("key").get<std::string>();
    for (const auto& c : columns)
      if (differing.count(c) && c != "key" && r.cells.count(c))
        out << "  " << c << "=" << csv_cell(r.cells.at(c));
    out << "\n";
  }
  return kExitOk;
}

}  // namespace granudrag::cli
