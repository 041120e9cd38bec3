// In-memory artifact content and its HDF5 file form.
//
// An artifact is a set of named numeric arrays (float64 or int64, any shape,
// each with a unit and a description) plus string attributes (manifest,
// summary, ...). Names may contain '/' to place arrays in HDF5 groups, so
// h5py/h5dump users see an ordinary self-describing file.
//
// The file follows the netCDF-4 conventions where they cost nothing, so that
// `xarray.open_dataset(path, engine="h5netcdf", group=...)` opens a grid with
// its coordinates: strings are variable-length UTF-8, each array's unit is
// its attribute "units" (CF's name, which xarray's plots label axes with),
// and an array may name
// its dimensions (`set_dims`). A dimension names a 1-D coordinate array of
// the same group (the array `field/x` is the dimension `x` of `field/...`);
// the writer makes it an HDF5 dimension scale and attaches it to every array
// of the group that uses it.
//
// Files are written so that equal content gives equal bytes: contiguous
// layout, no compression, object timestamps off, objects created in sorted
// name order. `content_hash` digests the content (names, types, shapes,
// values, units, attributes), not the file bytes, and is what the artifact
// store uses to detect damage.
//
// The file is verified before HDF5 parses a byte of it. libhdf5 trusts what
// it reads: a single flipped bit in its object headers can send it through
// uninitialised tables and crash the process, which no error check of ours
// could catch. So every file starts with a 512-byte user block (which HDF5
// reserves for the application and never reads) holding the SHA-256 and the
// length of the bytes after it; the reader checks both, and the whole
// header, before it hands the bytes to HDF5, and refuses the file otherwise.
// HDF5 builds and parses the file in memory (the core driver with a file
// image): the disk sees one plain write of the finished bytes and one plain
// read, so a full disk or an unreadable file is an ordinary I/O error with
// the system's reason, never a half-flushed HDF5 file left for the library
// to close at exit. Files written before the user block existed (their HDF5
// signature at byte 0) are read as before and reported as unverified, so the
// store can rewrite them with a checksum.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace granudrag::io {

struct Dataset {
  enum class Kind { Float64, Int64, Bytes };
  Kind kind = Kind::Float64;
  std::vector<double> f64;
  std::vector<std::int64_t> i64;
  std::vector<std::uint8_t> bytes;   // opaque content (a PNG, a CSV table), stored as uint8
  std::vector<std::uint64_t> shape;  // row-major; {} = scalar
  std::string unit;                  // e.g. "d", "sqrt(m/k_n)", "1"
  std::string description;
  std::vector<std::string> dims;  // one name per axis, or {} (see set_dims)
  std::size_t size() const {
    return kind == Kind::Float64 ? f64.size() : kind == Kind::Int64 ? i64.size() : bytes.size();
  }
};

class ArtifactData {
 public:
  // Adds a 1-D array (shape {n}) unless `shape` is given.
  void put(const std::string& name, std::vector<double> values, const std::string& unit,
           const std::string& description, std::vector<std::uint64_t> shape = {});
  void put_int(const std::string& name, std::vector<std::int64_t> values, const std::string& unit,
               const std::string& description, std::vector<std::uint64_t> shape = {});
  void put_bytes(const std::string& name, std::vector<std::uint8_t> values,
                 const std::string& description);
  void put_scalar(const std::string& name, double value, const std::string& unit,
                  const std::string& description);
  void put_scalar_int(const std::string& name, std::int64_t value, const std::string& unit,
                      const std::string& description);

  // Names the dimensions of dataset `name` (one per axis). Each must be the
  // leaf name of a 1-D dataset of the same group, of that axis's length,
  // whose own dims are {its leaf name} (a coordinate); checked on writing.
  void set_dims(const std::string& name, std::vector<std::string> dims);

  bool has(const std::string& name) const { return datasets_.count(name) != 0; }
  const Dataset& dataset(const std::string& name) const;
  const std::vector<double>& f64(const std::string& name) const;
  const std::vector<std::int64_t>& i64(const std::string& name) const;
  const std::vector<std::uint8_t>& bytes(const std::string& name) const;
  double scalar(const std::string& name) const;
  std::int64_t scalar_int(const std::string& name) const;

  void set_attribute(const std::string& name, const std::string& value);
  bool has_attribute(const std::string& name) const { return attributes_.count(name) != 0; }
  const std::string& attribute(const std::string& name) const;

  const std::map<std::string, Dataset>& datasets() const { return datasets_; }
  const std::map<std::string, std::string>& attributes() const { return attributes_; }

  // SHA-256 over every dataset and every attribute except `excluded_attribute`
  // (the one that stores this hash), in sorted order.
  std::string content_hash(const std::string& excluded_attribute) const;

 private:
  std::map<std::string, Dataset> datasets_;
  std::map<std::string, std::string> attributes_;
};

// The coordinate array of dimension `dim` of dataset `name`: the array of
// that leaf name in the same group ("field/sigma_xx", "x" -> "field/x").
std::string coordinate_name(const std::string& name, const std::string& dim);

class ArtifactFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The bytes of the artifact file of `data` (user block with the checksum,
// then the HDF5 file).
std::vector<std::uint8_t> artifact_file_bytes(const ArtifactData& data);
// Writes `data` to `path` (which must not be open elsewhere), replacing it;
// throws ArtifactFileError naming the system's reason ("No space left on
// device") when the bytes cannot be written.
void write_artifact_file(const std::string& path, const ArtifactData& data);
// The write(2) that write_artifact_file calls, replaceable by tests that
// inject a failing disk (errno set, -1 returned); null restores ::write.
using FileWriter = std::function<ssize_t(int fd, const void* data, std::size_t n)>;
void set_file_writer_for_testing(FileWriter writer);
// Tests only: write string attributes in the older form (fixed-length, "unit"), to
// check that such files are read and rewritten.
void set_fixed_length_strings_for_testing(bool fixed);
// Reads a whole artifact; throws ArtifactFileError when the file cannot be
// read, fails its checksum, or cannot be parsed as one (truncated, not HDF5,
// wrong types). `current` (if given) is set to false for a file in an older
// form: without the checksum block (parsed unverified), with fixed-length
// strings or with "unit" for "units". Its content is the same; the store writes it again.
ArtifactData read_artifact_file(const std::string& path, bool* current = nullptr);
// The same from bytes already in memory (`what` names them in errors).
ArtifactData parse_artifact_bytes(const std::vector<std::uint8_t>& bytes, const std::string& what,
                                  bool* current = nullptr);
// Reads only the root string attributes (for status and listings); the
// file is verified as by read_artifact_file.
std::map<std::string, std::string> read_artifact_attributes(const std::string& path);

}  // namespace granudrag::io
