// Typed, validated configuration loaded from YAML.
//
// A configuration is a flat map from dotted keys ("scene.phi") to typed
// values. Which keys exist, their types, units, defaults and allowed ranges is
// a Schema declared in code (the paper's schema lives in model/parameters.h);
// this file knows nothing about physics. A YAML file may name a base file with
// `extends: base.yaml` (resolved relative to the file) and override only what
// differs; lists replace lists whole.
//
// Bad input is refused before anything runs: every problem found is collected
// into one ConfigError whose message names file:line:column, the key, the bad
// value and the allowed range (or the nearest valid key for a misspelling).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace granudrag::io {

enum class ValueType { Bool, Int, Real, String, RealList };

using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

// Canonical, round-trip-exact text of a value (shortest decimal that parses
// back to the same double; strings JSON-quoted). Used in manifests and errors.
std::string canonical_text(const Value& v);
struct ParamSpec;
// Whether key `spec` with value v enters a manifest (false only for a key
// with manifest_omits_default at its default); a null spec enters.
bool enters_manifest(const ParamSpec* spec, const Value& v);
// The closest of `choices` to `word` (case-insensitive edit distance) when
// it is close enough to be a typo of it (one edit for a word of one or two
// letters, else max(2, |word| / 3)); else "". For did-you-mean hints.
std::string nearest_word(const std::string& word, const std::vector<std::string>& choices);
const char* type_name(ValueType t);

struct Range {
  std::optional<double> min, max;
  bool min_open = false, max_open = false;
  bool contains(double v) const;
  std::string describe(const std::string& name, bool integer = false) const;  // "0 < phi < 0.9"
};

struct ParamSpec {
  std::string key;  // dotted, e.g. "scene.phi"
  ValueType type;
  Value default_value;
  std::string unit;  // e.g. "d", "k_n d", "1"
  std::string doc;
  Range range;                       // numeric bounds (each list element too)
  std::vector<std::string> choices;  // for String: allowed values (empty = any)
  std::size_t min_list_size = 0;     // for RealList
  // A key added after artifacts were made with what its default does: at
  // the default it stays out of the manifests (their canonical text, so the
  // artifact keys those artifacts have are still theirs); any other value
  // enters them.
  bool manifest_omits_default = false;
};

struct SourceLocation {
  std::string file;         // empty: the schema default
  int line = 0;             // 1-based; 0 = unknown
  int column = 0;           // 1-based
  std::string str() const;  // "file:line:column" or "default"
};

class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

class Config;

// A named sweep: the `target` stage evaluated at every point of the
// Cartesian product of `grid` (key -> values, in file order), each point
// also applying `fixed`. Declared under `experiments:` in YAML; a config that
// extends another replaces an experiment of the same name whole.
struct Experiment {
  std::string name;
  std::string target;
  std::string description;
  std::vector<std::pair<std::string, std::vector<Value>>> grid;
  std::map<std::string, Value> fixed;
  SourceLocation location;
  // Every point as a set of overrides, in row-major order of the grid.
  std::vector<std::map<std::string, Value>> points() const;
};

// A cross-field rule: returns the problems it finds (already formatted with
// Config::where), or nothing.
using ConfigRule = std::function<std::vector<std::string>(const Config&)>;

class Schema {
 public:
  void add(ParamSpec spec);
  void add_rule(ConfigRule rule);
  const ParamSpec* find(const std::string& key) const;
  const std::vector<ParamSpec>& specs() const { return specs_; }
  const std::vector<ConfigRule>& rules() const { return rules_; }
  // The valid key closest to `key` by edit distance (for "did you mean").
  std::string nearest_key(const std::string& key) const;
  // The section ("scene", "drag", ...) closest to a misspelt section name.
  std::string nearest_section(const std::string& section) const;

 private:
  std::vector<ParamSpec> specs_;
  std::map<std::string, std::size_t> index_;
  std::vector<ConfigRule> rules_;
};

class Config {
 public:
  Config() = default;
  explicit Config(const Schema& schema);  // every key at its default

  const Value& value(const std::string& key) const;
  double real(const std::string& key) const;
  std::int64_t integer(const std::string& key) const;
  bool boolean(const std::string& key) const;
  const std::string& string(const std::string& key) const;
  const std::vector<double>& real_list(const std::string& key) const;

  // Where a key's value came from, and a message prefix "file:line: ".
  const SourceLocation& location(const std::string& key) const;
  std::string where(const std::string& key) const;

  // A copy with some keys replaced (used by sweeps); values are validated.
  Config with(const std::map<std::string, Value>& overrides, const std::string& origin) const;

  const std::map<std::string, Value>& values() const { return values_; }
  const std::map<std::string, Experiment>& experiments() const { return experiments_; }
  // The top-level `targets:` list: what `run` and `status` compute when no
  // target is named on the command line (stages, experiments, "figures");
  // empty: every experiment and every figure. A file that extends another
  // replaces its list.
  const std::vector<std::string>& default_targets() const { return default_targets_; }
  const SourceLocation& default_targets_location() const { return default_targets_location_; }
  const Schema& schema() const { return *schema_; }
  // The files this config was read from, outermost last.
  const std::vector<std::string>& files() const { return files_; }

 private:
  friend Config load_config(const std::string& path, const Schema& schema);
  friend Config parse_config(const std::string& text, const std::string& name,
                             const Schema& schema);
  const Schema* schema_ = nullptr;
  std::map<std::string, Value> values_;
  std::map<std::string, SourceLocation> locations_;
  std::map<std::string, Experiment> experiments_;
  std::vector<std::string> default_targets_;
  SourceLocation default_targets_location_;
  std::vector<std::string> files_;
};

// Reads a YAML file (following `extends`), validates it against the schema
// and the schema's rules. Throws ConfigError listing every problem.
Config load_config(const std::string& path, const Schema& schema);
// Same, from text (no `extends` allowed unless relative to the cwd); `name`
// stands for the file name in messages.
Config parse_config(const std::string& text, const std::string& name, const Schema& schema);

// Checks one value against its spec; returns a problem description or "".
std::string check_value(const ParamSpec& spec, const Value& v);

}  // namespace granudrag::io
