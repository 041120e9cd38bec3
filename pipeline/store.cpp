#include "pipeline/store.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "io/sha256.h"

namespace granudrag::pipeline {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- locks

ArtifactLock::ArtifactLock(const fs::path& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error("cannot open lock file " + path.string() + ": " +
                             std::strerror(errno) +
                             " (a task that must be computed needs a writable cache)");
  while (::flock(fd_, LOCK_EX) != 0) {
    if (errno != EINTR) {
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error("cannot lock " + path.string());
    }
  }
}

ArtifactLock::~ArtifactLock() {
  if (fd_ >= 0) {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
}

ArtifactLock& ArtifactLock::operator=(ArtifactLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) {
      ::flock(fd_, LOCK_UN);
      ::close(fd_);
    }
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

// ---------------------------------------------------------------- files

// Temporary names carry the host, the process and the thread, so writers on
// different hosts of a shared cache never pick the same name:
// `.tmp.<host>.<pid>.<thread>.<counter>`.
static std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == 0) return "host";
  std::string h(buf);
  for (char& c : h)
    if (c == '.' || c == '/') c = '_';
  return h;
}

static std::string unique_suffix() {
  static std::atomic<unsigned> counter{0};
  static const std::string host = host_name();
  std::ostringstream s;
  s << ".tmp." << host << "." << ::getpid() << "."
    << std::hash<std::thread::id>{}(std::this_thread::get_id()) << "." << counter++;
  return s.str();
}

static void fsync_path(const fs::path& p, bool directory) {
  int fd = ::open(p.c_str(), (directory ? O_RDONLY | O_DIRECTORY : O_RDONLY) | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Temporary files of this key left by a writer that was killed between
// writing and renaming (`<key>.h5.tmp.<host>.<pid>...`). Only those of this
// host whose process no longer exists are removed: a live writer's file
// (another thread or process here, or a job on another host of a shared
// cache, which holds no lock we could see) is never touched.
static void remove_leftover_temporaries(const fs::path& dir, const std::string& key) {
  static const std::string host = host_name();
  const std::string mark = ".tmp." + host + ".";
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(key, 0) != 0) continue;
    const std::size_t at = name.find(mark);
    if (at == std::string::npos) continue;
    const long pid = std::strtol(name.c_str() + at + mark.size(), nullptr, 10);
    if (pid <= 0 || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

void write_file_atomically(const fs::path& path, const std::string& contents) {
  fs::create_directories(path.parent_path());
  fs::path tmp = path;
  tmp += unique_suffix();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << contents;
    out.flush();
    if (!out) {
      const std::string why = std::strerror(errno);
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string() + ": " + why);
    }
  }
  fsync_path(tmp, false);
  fs::rename(tmp, path);
  fsync_path(path.parent_path(), true);
}

// ---------------------------------------------------------------- store

ArtifactStore::ArtifactStore(fs::path root) : root_(std::move(root)) {
  fs::create_directories(root_);
}

fs::path ArtifactStore::default_root(const std::string& flag_value) {
  if (!flag_value.empty()) return fs::path(flag_value);
  if (const char* env = std::getenv("GRANUDRAG_CACHE"); env && *env) return fs::path(env);
  return fs::path("cache");
}

fs::path ArtifactStore::path_for(const std::string& stage, const std::string& key) const {
  return root_ / stage / (key + ".h5");
}

static std::string verify(const io::ArtifactData& data, const std::string& key) {
  if (!data.has_attribute(kAttrContentHash)) return "no content hash (not a granudrag artifact)";
  if (!data.has_attribute(kAttrKey) || data.attribute(kAttrKey) != key)
    return "stored key does not match its file name";
  if (data.content_hash(kAttrContentHash) != data.attribute(kAttrContentHash))
    return "content does not match its SHA-256 (damaged)";
  try {
    Manifest m = Manifest::parse(data.attribute(kAttrManifest));
    if (m.key() != key) return "manifest does not hash to the key";
  } catch (const std::exception& e) {
    return std::string("unreadable manifest: ") + e.what();
  }
  return "";
}

ArtifactState ArtifactStore::check(const std::string& stage, const std::string& key,
                                   std::string* problem) const {
  fs::path p = path_for(stage, key);
  if (!fs::exists(p)) return ArtifactState::Missing;
  try {
    io::ArtifactData data = io::read_artifact_file(p.string());
    std::string why = verify(data, key);
    if (!why.empty()) {
      if (problem) *problem = why;
      return ArtifactState::Corrupt;
    }
  } catch (const std::exception& e) {
    if (problem) *problem = e.what();
    return ArtifactState::Corrupt;
  }
  return ArtifactState::Valid;
}

std::optional<io::ArtifactData> ArtifactStore::load(
    const std::string& stage, const std::string& key,
    const std::function<void(const std::string&)>& warn) {
  fs::path p = path_for(stage, key);
  if (!fs::exists(p)) return std::nullopt;
  std::string why;
  try {
    bool current = true;
    io::ArtifactData data = io::read_artifact_file(p.string(), &current);
    why = verify(data, key);
    if (why.empty()) {
      // A file in an older form (no checksum block, fixed-length strings):
      // its content checked out, so write it again in the current form (same
      // content, same key). A read-only cache keeps the old file.
      if (!current) {
        fs::path tmp = p;
        tmp += unique_suffix();
        try {
          io::write_artifact_file(tmp.string(), data);
          fs::rename(tmp, p);
        } catch (const std::exception&) {
          std::error_code ec;
          fs::remove(tmp, ec);
        }
      }
      return data;
    }
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (warn) warn("artifact " + p.string() + " is damaged (" + why + "); removed, recomputing");
  std::error_code ec;
  fs::remove(p, ec);
  return std::nullopt;
}

fs::path ArtifactStore::save(const Manifest& manifest, const std::string& task_label,
                             io::ArtifactData data, const Provenance& provenance) {
  const std::string key = manifest.key();
  data.set_attribute(kAttrManifest, manifest.canonical());
  data.set_attribute(kAttrKey, key);
  data.set_attribute(kAttrTask, task_label);
  data.set_attribute(kAttrFormat, "granudrag artifact 1");
  if (!data.has_attribute(kAttrSummary)) data.set_attribute(kAttrSummary, "{}");
  data.set_attribute(kAttrContentHash, data.content_hash(kAttrContentHash));

  fs::path final_path = path_for(manifest.stage, key);
  fs::create_directories(final_path.parent_path());
  remove_leftover_temporaries(final_path.parent_path(), key);
  fs::path tmp = final_path;
  tmp += unique_suffix();
  try {
    io::write_artifact_file(tmp.string(), data);
    fsync_path(tmp, false);
    fs::rename(tmp, final_path);
    fsync_path(final_path.parent_path(), true);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }

  nlohmann::json prov = {{"wall_seconds", provenance.wall_seconds},
                         {"threads", provenance.threads},
                         {"finished_utc", provenance.finished_utc},
                         {"host", provenance.host},
                         {"task", task_label}};
  if (!provenance.extended_from.empty()) prov["extended_from"] = provenance.extended_from;
  if (!provenance.software.empty()) prov["software"] = provenance.software;
  write_file_atomically(root_ / manifest.stage / (key + ".run.json"), prov.dump(2) + "\n");
  nlohmann::json record = {{"task", task_label}, {"key", key}, {"manifest", manifest.canonical()}};
  write_file_atomically(task_record_path(manifest.stage, task_label), record.dump(2) + "\n");
  return final_path;
}

std::optional<Provenance> ArtifactStore::provenance(const std::string& stage,
                                                    const std::string& key) const {
  fs::path p = root_ / stage / (key + ".run.json");
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    Provenance out;
    out.wall_seconds = j.value("wall_seconds", 0.0);
    out.threads = j.value("threads", 1);
    out.finished_utc = j.value("finished_utc", "");
    out.host = j.value("host", "");
    out.extended_from = j.value("extended_from", "");
    if (j.contains("software") && j["software"].is_object())
      for (const auto& [k, v] : j["software"].items())
        if (v.is_string()) out.software[k] = v.get<std::string>();
    return out;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

ArtifactLock ArtifactStore::lock(const std::string& stage, const std::string& key) const {
  fs::create_directories(root_ / stage);
  return ArtifactLock(root_ / stage / (key + ".lock"));
}

fs::path ArtifactStore::task_record_path(const std::string& stage,
                                         const std::string& task_label) const {
  return root_ / "tasks" / stage / (io::sha256_hex(task_label).substr(0, 32) + ".json");
}

std::optional<Manifest> ArtifactStore::last_manifest(const std::string& stage,
                                                     const std::string& task_label) const {
  std::ifstream in(task_record_path(stage, task_label));
  if (!in) return std::nullopt;
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("task", "") != task_label) return std::nullopt;
    return Manifest::parse(j.at("manifest").get<std::string>());
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<fs::path> ArtifactStore::find(const std::string& path_or_key) const {
  if (fs::exists(path_or_key) && fs::is_regular_file(path_or_key)) return fs::path(path_or_key);
  if (path_or_key.size() < 6) return std::nullopt;
  std::optional<fs::path> found;
  if (!fs::exists(root_)) return std::nullopt;
  for (const auto& stage_dir : fs::directory_iterator(root_)) {
    if (!stage_dir.is_directory()) continue;
    for (const auto& f : fs::directory_iterator(stage_dir.path())) {
      const auto name = f.path().filename().string();
      if (f.path().extension() != ".h5") continue;
      if (name.rfind(path_or_key, 0) == 0) {
        if (found) return std::nullopt;  // ambiguous prefix
        found = f.path();
      }
    }
  }
  return found;
}

}  // namespace granudrag::pipeline
