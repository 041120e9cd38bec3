// The content-addressed artifact store.
//
// Layout under the cache root (default ./cache, or $GRANUDRAG_CACHE, or
// --cache DIR):
//   <stage>/<key>.h5          the artifact (HDF5, byte-stable)
//   <stage>/<key>.run.json    provenance: wall time, threads, host, date
//                             (kept out of the .h5 so equal inputs give
//                             equal artifact bytes)
//   <stage>/<key>.lock        advisory lock (flock) held while computing
//   tasks/<stage>/<id>.json   the last manifest computed for a task label,
//                             so `status` can say what changed
//
// Writes go to a temporary file in the same folder (named with host, pid and
// thread), are fsync'ed and renamed into place, so a reader never sees half a
// file and an interrupted run leaves nothing behind but a stray temp file
// (removed on the next write of that key, if its writer's process on this
// host is gone). Every artifact file opens with the SHA-256 of its bytes,
// checked before HDF5 parses them (io/artifact_file.h), and stores the SHA-256
// of its own content, recomputed on loading; a file that fails either is
// reported, removed and treated as missing, never read as valid. A valid
// artifact is read without taking its lock, so a read-only cache works. Two local processes
// asking for one artifact serialise on its lock file: the second waits, then
// finds it cached. Across hosts of a shared cache (the slurm executor) no
// lock is relied on: concurrent writers of one key write distinct temporary
// files with identical content and each rename is atomic.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "io/artifact_file.h"
#include "pipeline/manifest.h"

namespace granudrag::pipeline {

inline constexpr const char* kAttrManifest = "granudrag_manifest";
inline constexpr const char* kAttrKey = "granudrag_key";
inline constexpr const char* kAttrSummary = "granudrag_summary";
inline constexpr const char* kAttrTask = "granudrag_task";
inline constexpr const char* kAttrContentHash = "granudrag_content_sha256";
inline constexpr const char* kAttrFormat = "granudrag_format";

enum class ArtifactState { Valid, Missing, Corrupt };

struct Provenance {
  double wall_seconds = 0;
  int threads = 1;
  std::string finished_utc;
  std::string host;
  std::string extended_from;  // key of the cached shorter run this one continued ("" if none)
  // The program that computed it (`granudrag --version`: version, git
  // commit, dirty tree, compiler, engine ISA); in the sidecar only, never in
  // the artifact, whose bytes must not depend on it.
  std::map<std::string, std::string> software;
};

class ArtifactLock {
 public:
  ArtifactLock() = default;
  explicit ArtifactLock(const std::filesystem::path& path);  // blocks until held
  ~ArtifactLock();
  ArtifactLock(ArtifactLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  ArtifactLock& operator=(ArtifactLock&& o) noexcept;
  ArtifactLock(const ArtifactLock&) = delete;
  ArtifactLock& operator=(const ArtifactLock&) = delete;

 private:
  int fd_ = -1;
};

class ArtifactStore {
 public:
  explicit ArtifactStore(std::filesystem::path root);
  // The cache root from a --cache value, else $GRANUDRAG_CACHE, else ./cache.
  static std::filesystem::path default_root(const std::string& flag_value);

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path path_for(const std::string& stage, const std::string& key) const;

  // Opens and verifies the artifact. `problem` receives why it is corrupt.
  ArtifactState check(const std::string& stage, const std::string& key,
                      std::string* problem = nullptr) const;
  // Loads a verified artifact; a corrupt one is removed (reported through
  // `warn`) and nullopt returned, as for a missing one.
  std::optional<io::ArtifactData> load(const std::string& stage, const std::string& key,
                                       const std::function<void(const std::string&)>& warn = {});
  // Stamps manifest, key, task label and content hash into `data` and writes
  // it atomically. Returns the final path.
  std::filesystem::path save(const Manifest& manifest, const std::string& task_label,
                             io::ArtifactData data, const Provenance& provenance);
  std::optional<Provenance> provenance(const std::string& stage, const std::string& key) const;

  ArtifactLock lock(const std::string& stage, const std::string& key) const;

  // Last manifest stored for a task label (for stale reasons).
  std::optional<Manifest> last_manifest(const std::string& stage,
                                        const std::string& task_label) const;

  // Finds an artifact by path, or by key or unique key prefix in any stage.
  std::optional<std::filesystem::path> find(const std::string& path_or_key) const;

 private:
  std::filesystem::path task_record_path(const std::string& stage,
                                         const std::string& task_label) const;
  std::filesystem::path root_;
};

// Writes `contents` to `path` atomically (temp file in the same folder,
// fsync, rename).
void write_file_atomically(const std::filesystem::path& path, const std::string& contents);

}  // namespace granudrag::pipeline
