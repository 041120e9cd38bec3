#include "pipeline/manifest.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "io/sha256.h"

namespace granudrag::pipeline {

std::string Manifest::canonical() const {
  using nlohmann::json;
  // Written by hand (not json::dump) so that number printing is ours and
  // exact: io::canonical_text gives the shortest round-trip decimal.
  std::string s = "{\"params\":{";
  bool first = true;
  for (const auto& [k, v] : params) {
    if (!first) s += ",";
    first = false;
    s += json(k).dump() + ":" + io::canonical_text(v);
  }
  s += "},\"stage\":" + json(stage).dump() + ",\"upstream\":{";
  first = true;
  for (const auto& [k, v] : upstream) {
    if (!first) s += ",";
    first = false;
    s += json(k).dump() + ":" + json(v).dump();
  }
  s += "},\"version\":" + std::to_string(version) + "}";
  return s;
}

std::string Manifest::key() const {
  return io::sha256_hex(canonical());
}

Manifest Manifest::parse(const std::string& text) {
  using nlohmann::json;
  json j = json::parse(text);
  Manifest m;
  m.stage = j.at("stage").get<std::string>();
  m.version = j.at("version").get<int>();
  for (const auto& [k, v] : j.at("params").items()) {
    if (v.is_boolean())
      m.params[k] = v.get<bool>();
    else if (v.is_number_integer())
      m.params[k] = v.get<std::int64_t>();
    else if (v.is_number_float())
      m.params[k] = v.get<double>();
    else if (v.is_string())
      m.params[k] = v.get<std::string>();
    else if (v.is_array())
      m.params[k] = v.get<std::vector<double>>();
    else
      throw std::runtime_error("manifest: unsupported value for " + k);
  }
  for (const auto& [k, v] : j.at("upstream").items()) m.upstream[k] = v.get<std::string>();
  return m;
}

std::vector<std::string> manifest_differences(const Manifest& before, const Manifest& now) {
  std::vector<std::string> out;
  if (before.stage != now.stage) out.push_back("stage " + before.stage + " -> " + now.stage);
  if (before.version != now.version)
    out.push_back("stage version changed " + std::to_string(before.version) + " -> " +
                  std::to_string(now.version));
  for (const auto& [k, v] : now.params) {
    auto it = before.params.find(k);
    if (it == before.params.end())
      out.push_back("key " + k + " entered the manifest (= " + io::canonical_text(v) +
                    "; newly declared, or off a default kept out of manifests)");
    else if (io::canonical_text(it->second) != io::canonical_text(v))
      out.push_back("key " + k + " changed " + io::canonical_text(it->second) + " -> " +
                    io::canonical_text(v));
  }
  for (const auto& [k, v] : before.params)
    if (!now.params.count(k))
      out.push_back("key " + k + " left the manifest (was " + io::canonical_text(v) +
                    "; no longer declared, or back at a default kept out of manifests)");
  for (const auto& [k, v] : now.upstream) {
    auto it = before.upstream.find(k);
    if (it == before.upstream.end())
      out.push_back("new upstream " + k);
    else if (it->second != v)
      out.push_back("upstream " + k + " changed (" + it->second.substr(0, 12) + " -> " +
                    v.substr(0, 12) + ")");
  }
  for (const auto& [k, v] : before.upstream)
    if (!now.upstream.count(k)) out.push_back("upstream " + k + " removed");
  return out;
}

}  // namespace granudrag::pipeline
