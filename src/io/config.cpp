// YAML loading with validation against a Schema; see config.h.
#include "io/config.h"

// A yaml-cpp map iterator's `->first` / `->second` live in a temporary:
// nodes taken from them are copied (a Node is a handle), never bound to a
// reference that outlives the statement.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>

namespace granudrag::io {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- values

static std::string real_text(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  std::string s(buf, res.ptr);
  // Keep reals recognisable as reals in manifests ("1" -> "1.0"); the text
  // still parses back to exactly the same double.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string canonical_text(const Value& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return real_text(d); }
    std::string operator()(const std::string& s) const { return nlohmann::json(s).dump(); }
    std::string operator()(const std::vector<double>& list) const {
      std::string out = "[";
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (i) out += ",";
        out += real_text(list[i]);
      }
      return out + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

bool enters_manifest(const ParamSpec* spec, const Value& v) {
  return !(spec && spec->manifest_omits_default &&
           canonical_text(v) == canonical_text(spec->default_value));
}

const char* type_name(ValueType t) {
  switch (t) {
    case ValueType::Bool:
      return "a boolean (true/false)";
    case ValueType::Int:
      return "an integer";
    case ValueType::Real:
      return "a number";
    case ValueType::String:
      return "a string";
    case ValueType::RealList:
      return "a list of numbers";
  }
  return "?";
}

bool Range::contains(double v) const {
  if (min && (min_open ? !(v > *min) : !(v >= *min))) return false;
  if (max && (max_open ? !(v < *max) : !(v <= *max))) return false;
  return true;
}

std::string Range::describe(const std::string& name, bool integer) const {
  auto num = [integer](double v) {
    return integer ? std::to_string(static_cast<long long>(v)) : real_text(v);
  };
  std::string s;
  if (min) s += num(*min) + (min_open ? " < " : " <= ");
  s += name;
  if (max) s += std::string(max_open ? " < " : " <= ") + num(*max);
  if (!min && !max) s += " any value";
  return s;
}

std::string SourceLocation::str() const {
  if (file.empty()) return "default";
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (column > 0) s += ":" + std::to_string(column);
  return s;
}

static std::string join_lines(const std::vector<std::string>& problems) {
  std::string s;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i) s += "\n";
    s += problems[i];
  }
  return s;
}

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(join_lines(problems)), problems_(std::move(problems)) {}

// ---------------------------------------------------------------- schema

void Schema::add(ParamSpec spec) {
  if (index_.count(spec.key)) throw std::logic_error("schema: duplicate key " + spec.key);
  // Every number has finite bounds, so that the arithmetic downstream (sample
  // counts, step counts, sizes) can hold any value a config may give.
  if ((spec.type == ValueType::Int || spec.type == ValueType::Real ||
       spec.type == ValueType::RealList) &&
      !(spec.range.min && spec.range.max && std::isfinite(*spec.range.min) &&
        std::isfinite(*spec.range.max)))
    throw std::logic_error("schema: " + spec.key + " needs a finite range");
  std::string problem = check_value(spec, spec.default_value);
  if (!problem.empty()) throw std::logic_error("schema: default of " + spec.key + ": " + problem);
  index_[spec.key] = specs_.size();
  specs_.push_back(std::move(spec));
}

void Schema::add_rule(ConfigRule rule) {
  rules_.push_back(std::move(rule));
}

const ParamSpec* Schema::find(const std::string& key) const {
  auto it = index_.find(key);
  return it == index_.end() ? nullptr : &specs_[it->second];
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (std::tolower(a[i - 1]) == std::tolower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest_word(const std::string& word, const std::vector<std::string>& choices) {
  std::string best;
  // One edit for a word of one or two letters; two (a swapped pair, "rnu")
  // or a third of the word for longer ones.
  std::size_t best_d = (word.size() <= 2 ? 1 : std::max<std::size_t>(2, word.size() / 3)) + 1;
  for (const auto& c : choices) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best = c, best_d = d;
  }
  return best;
}

std::string Schema::nearest_section(const std::string& section) const {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& s : specs_) {
    // Every proper prefix of a key ending at a dot is a section.
    for (std::size_t p = s.key.find('.'); p != std::string::npos; p = s.key.find('.', p + 1)) {
      std::string candidate = s.key.substr(0, p);
      std::size_t d = edit_distance(section, candidate);
      if (d < best_d) best_d = d, best = candidate;
    }
  }
  return best;
}

std::string Schema::nearest_key(const std::string& key) const {
  // A key put in the wrong section ("contact.mu_b") most likely means the
  // key of the same name in another section ("bottom.mu_b").
  const std::string leaf = key.substr(key.rfind('.') + 1);
  std::vector<std::string> same_leaf;
  for (const auto& s : specs_)
    if (s.key.substr(s.key.rfind('.') + 1) == leaf) same_leaf.push_back(s.key);
  if (same_leaf.size() == 1) return same_leaf.front();
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& s : specs_) {
    std::size_t d = edit_distance(key, s.key);
    if (d < best_d) best_d = d, best = s.key;
  }
  return best;
}

// ---------------------------------------------------------------- checks

std::string check_value(const ParamSpec& spec, const Value& v) {
  auto name = spec.key.substr(spec.key.rfind('.') + 1);
  auto range_problem = [&](double x) -> std::string {
    if (!std::isfinite(x)) return "is not a finite number";
    if (!spec.range.contains(x))
      return "is out of range: allowed " + spec.range.describe(name, spec.type == ValueType::Int);
    return "";
  };
  switch (spec.type) {
    case ValueType::Bool:
      if (!std::holds_alternative<bool>(v)) return std::string("must be ") + type_name(spec.type);
      return "";
    case ValueType::Int:
      if (!std::holds_alternative<std::int64_t>(v))
        return std::string("must be ") + type_name(spec.type);
      return range_problem(static_cast<double>(std::get<std::int64_t>(v)));
    case ValueType::Real:
      if (!std::holds_alternative<double>(v)) return std::string("must be ") + type_name(spec.type);
      return range_problem(std::get<double>(v));
    case ValueType::String: {
      if (!std::holds_alternative<std::string>(v))
        return std::string("must be ") + type_name(spec.type);
      const auto& s = std::get<std::string>(v);
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
        std::string allowed;
        for (const auto& c : spec.choices) allowed += (allowed.empty() ? "" : ", ") + c;
        return "is not one of the allowed values: " + allowed;
      }
      return "";
    }
    case ValueType::RealList: {
      if (!std::holds_alternative<std::vector<double>>(v))
        return std::string("must be ") + type_name(spec.type);
      const auto& list = std::get<std::vector<double>>(v);
      if (list.size() < spec.min_list_size)
        return list.empty() ? "is an empty list: at least " + std::to_string(spec.min_list_size) +
                                  " value(s) needed"
                            : "has too few values: at least " + std::to_string(spec.min_list_size) +
                                  " needed";
      for (double x : list) {
        std::string p = range_problem(x);
        if (!p.empty()) return "has an element " + real_text(x) + " that " + p;
      }
      return "";
    }
  }
  return "unknown type";
}

// ---------------------------------------------------------------- experiments

std::vector<std::map<std::string, Value>> Experiment::points() const {
  std::vector<std::map<std::string, Value>> out = {fixed};
  for (const auto& [key, values] : grid) {
    std::vector<std::map<std::string, Value>> next;
    for (const auto& partial : out)
      for (const auto& v : values) {
        auto p = partial;
        p[key] = v;
        next.push_back(std::move(p));
      }
    out = std::move(next);
  }
  return out;
}

// ---------------------------------------------------------------- config

Config::Config(const Schema& schema) : schema_(&schema) {
  for (const auto& s : schema.specs()) {
    values_[s.key] = s.default_value;
    locations_[s.key] = SourceLocation{};
  }
}

const Value& Config::value(const std::string& key) const {
  auto it = values_.find(key);
  if (it == values_.end()) throw std::out_of_range("config has no key " + key);
  return it->second;
}
double Config::real(const std::string& key) const {
  return std::get<double>(value(key));
}
std::int64_t Config::integer(const std::string& key) const {
  return std::get<std::int64_t>(value(key));
}
bool Config::boolean(const std::string& key) const {
  return std::get<bool>(value(key));
}
const std::string& Config::string(const std::string& key) const {
  return std::get<std::string>(value(key));
}
const std::vector<double>& Config::real_list(const std::string& key) const {
  return std::get<std::vector<double>>(value(key));
}

const SourceLocation& Config::location(const std::string& key) const {
  static const SourceLocation none{};
  auto it = locations_.find(key);
  return it == locations_.end() ? none : it->second;
}

std::string Config::where(const std::string& key) const {
  const auto& loc = location(key);
  SourceLocation no_column = loc;
  no_column.column = 0;
  return (loc.file.empty() ? std::string("(default)") : no_column.str()) + ": ";
}

static std::vector<std::string> run_rules(const Config& c) {
  std::vector<std::string> problems;
  for (const auto& rule : c.schema().rules()) {
    auto p = rule(c);
    problems.insert(problems.end(), p.begin(), p.end());
  }
  return problems;
}

Config Config::with(const std::map<std::string, Value>& overrides,
                    const std::string& origin) const {
  Config out = *this;
  std::vector<std::string> problems;
  for (const auto& [key, v] : overrides) {
    const ParamSpec* spec = schema_->find(key);
    if (!spec) {
      problems.push_back(origin + ": unknown key '" + key + "'; did you mean '" +
                         schema_->nearest_key(key) + "'?");
      continue;
    }
    Value val = v;
    if (spec->type == ValueType::Real && std::holds_alternative<std::int64_t>(val))
      val = static_cast<double>(std::get<std::int64_t>(val));
    std::string p = check_value(*spec, val);
    if (!p.empty()) {
      problems.push_back(origin + ": " + key + " = " + canonical_text(val) + " " + p);
      continue;
    }
    out.values_[key] = val;
    out.locations_[key] = SourceLocation{origin, 0, 0};
  }
  if (problems.empty()) problems = run_rules(out);
  if (!problems.empty()) throw ConfigError(problems);
  return out;
}

// ---------------------------------------------------------------- YAML

namespace {

struct Utf8Problem {
  std::size_t offset = std::string::npos;
  int line = 1, column = 1;
  std::string byte_hex;
};

// The first byte that does not start or continue a well-formed UTF-8
// sequence (RFC 3629: no overlong forms, no surrogates, at most U+10FFFF).
Utf8Problem first_invalid_utf8(const std::string& text) {
  Utf8Problem p;
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  int line = 1, column = 1;
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xbf;  // allowed range of the second byte
    if (c < 0x80)
      len = 1;
    else if (c >= 0xc2 && c <= 0xdf)
      len = 2;
    else if (c == 0xe0)
      len = 3, lo = 0xa0;
    else if ((c >= 0xe1 && c <= 0xec) || c == 0xee || c == 0xef)
      len = 3;
    else if (c == 0xed)
      len = 3, hi = 0x9f;
    else if (c == 0xf0)
      len = 4, lo = 0x90;
    else if (c >= 0xf1 && c <= 0xf3)
      len = 4;
    else if (c == 0xf4)
      len = 4, hi = 0x8f;
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) {
      const unsigned char b = s[i + k];
      ok = k == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xbf);
    }
    if (!ok) {
      static const char* hex = "0123456789abcdef";
      p.offset = i;
      p.line = line;
      p.column = column;
      p.byte_hex = {hex[c >> 4], hex[c & 15]};
      return p;
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += len;
  }
  return p;
}

struct Entry {
  Value value;
  SourceLocation loc;
};

struct Loader {
  explicit Loader(const Schema& s) : schema(s) {}
  const Schema& schema;
  std::vector<std::string> problems;
  std::set<std::string> visiting;
  std::vector<std::string> files;
  std::map<std::string, Experiment> experiments;    // merged by name, later files win
  std::optional<std::vector<std::string>> targets;  // the outermost file's list
  SourceLocation targets_location;
  bool allow_empty_text = false;  // parse_config: text built in memory may be empty (defaults)
  // Problems with a key's value, by key, so that a file extending the one
  // with the problem and setting the same key can be named beside it.
  std::vector<std::pair<std::string, std::size_t>> value_problems;

  SourceLocation at(const std::string& file, const YAML::Node& n) const {
    YAML::Mark m = n.Mark();
    if (m.is_null()) return SourceLocation{file, 0, 0};
    return SourceLocation{file, m.line + 1, m.column + 1};
  }

  // A key given twice in one mapping: YAML leaves the choice to the reader
  // (yaml-cpp keeps both), so it is refused with both lines.
  void refuse_duplicates(const YAML::Node& map, const std::string& prefix,
                         const std::string& file) {
    if (!map.IsMap()) return;
    std::map<std::string, SourceLocation> first;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string key =
          prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
      const SourceLocation here = at(file, it->first);
      auto [seen, inserted] = first.emplace(key, here);
      if (!inserted)
        problems.push_back(here.str() + ": '" + key + "' is given twice in one mapping (first at " +
                           seen->second.str() + "); keep one");
    }
  }

  bool is_section(const std::string& prefix) const {
    for (const auto& s : schema.specs())
      if (s.key.rfind(prefix + ".", 0) == 0) return true;
    return false;
  }

  // Converts a YAML node to the spec's type; returns nullopt and records a
  // problem when it cannot.
  std::optional<Value> convert(const ParamSpec& spec, const YAML::Node& n,
                               const SourceLocation& loc) {
    auto where = [&] {
      SourceLocation l = loc;
      l.column = 0;
      return l.str() + ": ";
    };
    auto scalar_text = [&]() -> std::string {
      if (n.IsScalar()) return "'" + n.Scalar() + "'";
      if (n.IsSequence()) return "a list";
      if (n.IsMap()) return "a mapping";
      return "nothing";
    };
    auto wrong_type = [&] {
      std::string allowed;
      if (spec.type == ValueType::Int || spec.type == ValueType::Real ||
          spec.type == ValueType::RealList)
        allowed = "; allowed " + spec.range.describe(spec.key.substr(spec.key.rfind('.') + 1),
                                                     spec.type == ValueType::Int);
      problems.push_back(where() + spec.key + " = " + scalar_text() +
                         " has the wrong type: " + "expected " + type_name(spec.type) + allowed);
      return std::nullopt;
    };
    auto quoted = [&](const YAML::Node& node) -> bool {
      if (!node.IsScalar() || node.Tag() != "!") return false;
      problems.push_back(where() + spec.key + " = \"" + node.Scalar() +
                         "\" is a quoted string: expected " + type_name(spec.type) +
                         " (write it without quotes)");
      return true;
    };
    if (spec.type != ValueType::String && spec.type != ValueType::RealList && quoted(n))
      return std::nullopt;
    if (spec.type == ValueType::RealList && n.IsSequence())
      for (const auto& e : n)
        if (quoted(e)) return std::nullopt;
    try {
      switch (spec.type) {
        case ValueType::Bool: {
          if (!n.IsScalar()) return wrong_type();
          bool b;
          if (!YAML::convert<bool>::decode(n, b)) return wrong_type();
          return Value{b};
        }
        case ValueType::Int: {
          if (!n.IsScalar()) return wrong_type();
          const std::string& s = n.Scalar();
          std::int64_t i = 0;
          auto res = std::from_chars(s.data(), s.data() + s.size(), i);
          if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return wrong_type();
          return Value{i};
        }
        case ValueType::Real: {
          if (!n.IsScalar()) return wrong_type();
          const std::string& s = n.Scalar();
          double d = 0;
          auto res = std::from_chars(s.data(), s.data() + s.size(), d);
          if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return wrong_type();
          return Value{d};
        }
        case ValueType::String: {
          if (!n.IsScalar()) return wrong_type();
          return Value{n.Scalar()};
        }
        case ValueType::RealList: {
          if (!n.IsSequence()) return wrong_type();
          std::vector<double> list;
          for (const auto& e : n) {
            if (!e.IsScalar()) return wrong_type();
            const std::string& s = e.Scalar();
            double d = 0;
            auto res = std::from_chars(s.data(), s.data() + s.size(), d);
            if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return wrong_type();
            list.push_back(d);
          }
          return Value{list};
        }
      }
    } catch (const YAML::Exception&) {
      return wrong_type();
    }
    return std::nullopt;
  }

  // One typed value for `key` from a YAML node, checked against its spec.
  std::optional<Value> typed(const std::string& key, const YAML::Node& v, const YAML::Node& k,
                             const std::string& file) {
    const ParamSpec* spec = schema.find(key);
    if (!spec) {
      problems.push_back(at(file, k).str() + ": unknown key '" + key + "'; did you mean '" +
                         schema.nearest_key(key) + "'?");
      return std::nullopt;
    }
    SourceLocation vloc = at(file, v);
    auto val = convert(*spec, v, vloc);
    if (!val) return std::nullopt;
    std::string p = check_value(*spec, *val);
    if (!p.empty()) {
      vloc.column = 0;
      problems.push_back(vloc.str() + ": " + key + " = " + canonical_text(*val) + " " + p);
      return std::nullopt;
    }
    return val;
  }

  void read_experiments(const YAML::Node& node, const std::string& file,
                        std::map<std::string, Experiment>& out) {
    if (!node.IsMap()) {
      problems.push_back(at(file, node).str() +
                         ": experiments must map names to {target, grid, fixed}");
      return;
    }
    refuse_duplicates(node, "experiments", file);
    for (auto it = node.begin(); it != node.end(); ++it) {
      Experiment e;
      e.name = it->first.Scalar();
      e.location = at(file, it->first);
      const YAML::Node body = it->second;  // a copy: the iterator's pair is a temporary
      if (!body.IsMap()) {
        problems.push_back(e.location.str() + ": experiment " + e.name +
                           " must be a mapping with target, grid and fixed");
        continue;
      }
      refuse_duplicates(body, "experiments." + e.name, file);
      for (auto f = body.begin(); f != body.end(); ++f) {
        const std::string field = f->first.Scalar();
        const YAML::Node v = f->second;  // a copy: the iterator's pair is a temporary
        if (field == "target" && v.IsScalar()) {
          e.target = v.Scalar();
        } else if (field == "description" && v.IsScalar()) {
          e.description = v.Scalar();
        } else if (field == "grid" && v.IsMap()) {
          refuse_duplicates(v, "experiments." + e.name + ".grid", file);
          if (v.size() == 0)
            problems.push_back(at(file, f->first).str() + ": experiment " + e.name +
                               ": grid is empty; give at least one key with a list of values, "
                               "or leave grid out for a single point");
          for (auto g = v.begin(); g != v.end(); ++g) {
            const YAML::Node gk = g->first, gv = g->second;  // copies, as above
            const std::string key = gk.Scalar();
            if (!gv.IsSequence() || gv.size() == 0) {
              problems.push_back(at(file, gk).str() + ": experiment " + e.name + ": grid." + key +
                                 " must be a non-empty list of values");
              continue;
            }
            std::vector<Value> values;
            bool ok = true;
            for (const auto& el : gv) {
              auto val = typed(key, el, gk, file);
              if (!val) {
                ok = false;
                break;
              }
              values.push_back(*val);
            }
            if (ok) e.grid.emplace_back(key, std::move(values));
          }
        } else if (field == "fixed" && v.IsMap()) {
          std::map<std::string, Entry> flat;
          walk(v, "", file, flat);
          for (auto& [k, entry] : flat) e.fixed[k] = entry.value;
        } else {
          problems.push_back(at(file, f->first).str() + ": experiment " + e.name +
                             ": unknown or malformed field '" + field +
                             "' (allowed: target, description, grid, fixed)");
        }
      }
      if (e.target.empty())
        problems.push_back(e.location.str() + ": experiment " + e.name + " needs a target stage");
      out[e.name] = std::move(e);
    }
  }

  void walk(const YAML::Node& node, const std::string& prefix, const std::string& file,
            std::map<std::string, Entry>& out) {
    refuse_duplicates(node, prefix, file);
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node k = it->first;   // a copy: the iterator's pair is a temporary
      const YAML::Node v = it->second;  // a copy: the iterator's pair is a temporary
      SourceLocation kloc = at(file, k);
      if (!k.IsScalar()) {
        problems.push_back(kloc.str() + ": keys must be plain names");
        continue;
      }
      std::string key = prefix.empty() ? k.Scalar() : prefix + "." + k.Scalar();
      if (prefix.empty() && (key == "extends" || key == "experiments" || key == "targets"))
        continue;  // handled by load_text()
      const ParamSpec* spec = schema.find(key);
      if (!spec) {
        if (v.IsMap() && is_section(key)) {
          walk(v, key, file, out);
        } else if (v.IsMap()) {
          problems.push_back(kloc.str() + ": unknown section '" + key + "'; did you mean '" +
                             schema.nearest_section(key) + "'?");
        } else {
          problems.push_back(kloc.str() + ": unknown key '" + key + "'; did you mean '" +
                             schema.nearest_key(key) + "'?");
        }
        continue;
      }
      SourceLocation vloc = at(file, v);
      if (vloc.line == 0) vloc = kloc;
      const std::size_t before = problems.size();
      auto val = convert(*spec, v, vloc);
      if (val) {
        std::string p = check_value(*spec, *val);
        if (!p.empty()) {
          SourceLocation l = vloc;
          l.column = 0;
          problems.push_back(l.str() + ": " + key + " = " + canonical_text(*val) + " " + p);
          val.reset();
        }
      }
      if (!val) {
        for (std::size_t i = before; i < problems.size(); ++i) value_problems.emplace_back(key, i);
        continue;
      }
      out[key] = Entry{*val, vloc};
    }
  }

  // Reads one document, following `extends` first; returns the explicitly
  // set entries (later files override earlier ones).
  std::map<std::string, Entry> load_text(const std::string& text, const std::string& name,
                                         const fs::path& base_dir) {
    std::map<std::string, Entry> entries;
    if (const auto bad = first_invalid_utf8(text); bad.offset != std::string::npos) {
      problems.push_back(name + ":" + std::to_string(bad.line) + ":" + std::to_string(bad.column) +
                         ": not valid UTF-8 (byte 0x" + bad.byte_hex + "); save the file as UTF-8");
      return entries;
    }
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      problems.push_back(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                         std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
      return entries;
    }
    if (root.IsNull() && allow_empty_text) return entries;
    if (root.IsNull()) {
      problems.push_back(name +
                         ": the config is empty (no keys, or only comments); a config that means "
                         "the paper as it is says 'extends: paper.yaml'");
      return entries;
    }
    if (!root.IsMap()) {
      problems.push_back(name + ": the top level must be a mapping of keys to values");
      return entries;
    }
    if (auto ext = root["extends"]) {
      if (!ext.IsScalar()) {
        problems.push_back(at(name, ext).str() + ": extends must name one file");
      } else {
        fs::path base = base_dir / ext.Scalar();
        auto base_entries = load_file(base, at(name, ext));
        entries = std::move(base_entries);
      }
    }
    const std::size_t inherited = value_problems.size();
    std::map<std::string, Entry> own;
    walk(root, "", name, own);
    // A bad value in a base file that this file sets again: name both lines.
    for (std::size_t i = 0; i < inherited; ++i)
      if (auto it = own.find(value_problems[i].first); it != own.end())
        problems[value_problems[i].second] +=
            " (" + name + (it->second.loc.line ? ":" + std::to_string(it->second.loc.line) : "") +
            " sets it to " + canonical_text(it->second.value) +
            ", but the base must be valid on "
            "its own)";
    if (auto tg = root["targets"]) {
      std::vector<std::string> names;
      bool ok = tg.IsSequence() && tg.size() > 0;
      if (ok)
        for (const auto& el : tg) {
          if (!el.IsScalar() || el.Scalar().empty()) {
            ok = false;
            break;
          }
          names.push_back(el.Scalar());
        }
      if (!ok) {
        problems.push_back(at(name, tg).str() +
                           ": targets must be a non-empty list of stage or experiment names");
      } else {
        targets = std::move(names);
        targets_location = at(name, tg);
      }
    }
    if (auto ex = root["experiments"]) {
      std::map<std::string, Experiment> mine;
      read_experiments(ex, name, mine);
      for (auto& [k, e] : mine) experiments[k] = std::move(e);
    }
    for (auto& [k, e] : own) entries[k] = std::move(e);
    return entries;
  }

  std::map<std::string, Entry> load_file(const fs::path& path, const SourceLocation& from) {
    std::error_code ec;
    fs::path canon = fs::weakly_canonical(path, ec);
    std::string shown = path.lexically_normal().string();
    const std::string origin = from.file.empty() ? shown : from.str();
    const fs::file_status st = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory) {
      problems.push_back(origin + ": cannot read config file '" + shown + "': " + ec.message());
      return {};
    }
    if (!fs::exists(st)) {
      problems.push_back(origin + ": cannot read config file '" + shown + "': no such file");
      return {};
    }
    if (fs::is_directory(st)) {
      problems.push_back(origin + ": '" + shown + "' is a directory, not a config file");
      return {};
    }
    // A device or a pipe (/dev/zero, a FIFO) would be read forever.
    if (!fs::is_regular_file(st)) {
      problems.push_back(origin + ": '" + shown + "' is not a regular file");
      return {};
    }
    constexpr std::uintmax_t kMaxConfigBytes = 1u << 20;
    if (const auto size = fs::file_size(path, ec); !ec && size > kMaxConfigBytes) {
      problems.push_back(origin + ": '" + shown + "' is " + std::to_string(size) +
                         " bytes; a config file is at most 1 MiB");
      return {};
    }
    if (visiting.count(canon.string())) {
      problems.push_back(from.str() + ": 'extends' forms a cycle through " + shown);
      return {};
    }
    visiting.insert(canon.string());
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      problems.push_back(origin + ": cannot read config file '" + shown +
                         "': " + std::strerror(errno));
      visiting.erase(canon.string());
      return {};
    }
    std::stringstream ss;
    ss << in.rdbuf();
    if (in.bad()) {
      problems.push_back(shown + ": cannot read config file: " + std::strerror(errno));
      visiting.erase(canon.string());
      return {};
    }
    auto entries = load_text(ss.str(), shown, path.parent_path());
    files.push_back(shown);
    visiting.erase(canon.string());
    return entries;
  }
};

}  // namespace

Config load_config(const std::string& path, const Schema& schema) {
  Loader loader(schema);
  auto entries = loader.load_file(fs::path(path), SourceLocation{});
  if (!loader.problems.empty()) throw ConfigError(loader.problems);
  Config c(schema);
  for (auto& [k, e] : entries) {
    c.values_[k] = e.value;
    c.locations_[k] = e.loc;
  }
  c.files_ = loader.files;
  c.experiments_ = loader.experiments;
  if (loader.targets) {
    c.default_targets_ = *loader.targets;
    c.default_targets_location_ = loader.targets_location;
  }
  auto problems = run_rules(c);
  if (!problems.empty()) throw ConfigError(problems);
  return c;
}

Config parse_config(const std::string& text, const std::string& name, const Schema& schema) {
  Loader loader(schema);
  loader.allow_empty_text = true;
  auto entries = loader.load_text(text, name, fs::current_path());
  if (!loader.problems.empty()) throw ConfigError(loader.problems);
  Config c(schema);
  for (auto& [k, e] : entries) {
    c.values_[k] = e.value;
    c.locations_[k] = e.loc;
  }
  c.files_ = {name};
  c.experiments_ = loader.experiments;
  if (loader.targets) {
    c.default_targets_ = *loader.targets;
    c.default_targets_location_ = loader.targets_location;
  }
  auto problems = run_rules(c);
  if (!problems.empty()) throw ConfigError(problems);
  return c;
}

}  // namespace granudrag::io
