// HDF5 form of an artifact, through the HDF5 C API; see artifact_file.h.
#include "io/artifact_file.h"

#include <fcntl.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <csignal>
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#include <sanitizer/common_interface_defs.h>
#endif
#endif
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>

#include "io/sha256.h"

namespace granudrag::io {

// ---------------------------------------------------------------- content

static void check_shape(const std::string& name, std::size_t n, std::vector<std::uint64_t>& shape) {
  if (shape.empty()) {
    shape = {n};
    return;
  }
  std::uint64_t prod = 1;
  for (auto s : shape) prod *= s;
  if (prod != n) throw std::invalid_argument("artifact dataset " + name + ": shape mismatch");
}

void ArtifactData::put(const std::string& name, std::vector<double> values, const std::string& unit,
                       const std::string& description, std::vector<std::uint64_t> shape) {
  check_shape(name, values.size(), shape);
  Dataset d;
  d.kind = Dataset::Kind::Float64;
  d.f64 = std::move(values);
  d.shape = std::move(shape);
  d.unit = unit;
  d.description = description;
  datasets_[name] = std::move(d);
}

void ArtifactData::put_int(const std::string& name, std::vector<std::int64_t> values,
                           const std::string& unit, const std::string& description,
                           std::vector<std::uint64_t> shape) {
  check_shape(name, values.size(), shape);
  Dataset d;
  d.kind = Dataset::Kind::Int64;
  d.i64 = std::move(values);
  d.shape = std::move(shape);
  d.unit = unit;
  d.description = description;
  datasets_[name] = std::move(d);
}

void ArtifactData::put_bytes(const std::string& name, std::vector<std::uint8_t> values,
                             const std::string& description) {
  Dataset d;
  d.kind = Dataset::Kind::Bytes;
  d.shape = {values.size()};
  d.bytes = std::move(values);
  d.unit = "bytes";
  d.description = description;
  datasets_[name] = std::move(d);
}

void ArtifactData::put_scalar(const std::string& name, double value, const std::string& unit,
                              const std::string& description) {
  Dataset d;
  d.kind = Dataset::Kind::Float64;
  d.f64 = {value};
  d.unit = unit;
  d.description = description;
  datasets_[name] = std::move(d);
}

void ArtifactData::put_scalar_int(const std::string& name, std::int64_t value,
                                  const std::string& unit, const std::string& description) {
  Dataset d;
  d.kind = Dataset::Kind::Int64;
  d.i64 = {value};
  d.unit = unit;
  d.description = description;
  datasets_[name] = std::move(d);
}

void ArtifactData::set_dims(const std::string& name, std::vector<std::string> dims) {
  auto it = datasets_.find(name);
  if (it == datasets_.end())
    throw std::invalid_argument("artifact dataset " + name + ": set_dims before put");
  if (dims.size() != it->second.shape.size())
    throw std::invalid_argument("artifact dataset " + name + ": " + std::to_string(dims.size()) +
                                " dimension names for rank " +
                                std::to_string(it->second.shape.size()));
  for (const auto& d : dims)
    if (d.empty() || d.find('/') != std::string::npos)
      throw std::invalid_argument("artifact dataset " + name + ": bad dimension name '" + d + "'");
  it->second.dims = std::move(dims);
}

std::string coordinate_name(const std::string& name, const std::string& dim) {
  const auto slash = name.rfind('/');
  return (slash == std::string::npos ? "" : name.substr(0, slash + 1)) + dim;
}

const Dataset& ArtifactData::dataset(const std::string& name) const {
  auto it = datasets_.find(name);
  if (it == datasets_.end()) throw std::out_of_range("artifact has no dataset '" + name + "'");
  return it->second;
}

const std::vector<double>& ArtifactData::f64(const std::string& name) const {
  const Dataset& d = dataset(name);
  if (d.kind != Dataset::Kind::Float64)
    throw std::out_of_range("artifact dataset '" + name + "' is not float64");
  return d.f64;
}

const std::vector<std::int64_t>& ArtifactData::i64(const std::string& name) const {
  const Dataset& d = dataset(name);
  if (d.kind != Dataset::Kind::Int64)
    throw std::out_of_range("artifact dataset '" + name + "' is not int64");
  return d.i64;
}

const std::vector<std::uint8_t>& ArtifactData::bytes(const std::string& name) const {
  const Dataset& d = dataset(name);
  if (d.kind != Dataset::Kind::Bytes)
    throw std::out_of_range("artifact dataset '" + name + "' is not a byte array");
  return d.bytes;
}

double ArtifactData::scalar(const std::string& name) const {
  const auto& v = f64(name);
  if (v.size() != 1) throw std::out_of_range("artifact dataset '" + name + "' is not a scalar");
  return v[0];
}

std::int64_t ArtifactData::scalar_int(const std::string& name) const {
  const auto& v = i64(name);
  if (v.size() != 1) throw std::out_of_range("artifact dataset '" + name + "' is not a scalar");
  return v[0];
}

void ArtifactData::set_attribute(const std::string& name, const std::string& value) {
  attributes_[name] = value;
}

const std::string& ArtifactData::attribute(const std::string& name) const {
  auto it = attributes_.find(name);
  if (it == attributes_.end()) throw std::out_of_range("artifact has no attribute '" + name + "'");
  return it->second;
}

std::string ArtifactData::content_hash(const std::string& excluded_attribute) const {
  Sha256 h;
  h.update_field("granudrag-artifact-content-v1");
  for (const auto& [name, d] : datasets_) {
    h.update_field(name);
    h.update_field(d.kind == Dataset::Kind::Float64 ? "f64"
                   : d.kind == Dataset::Kind::Int64 ? "i64"
                                                    : "u8");
    std::string shape;
    for (auto s : d.shape) shape += std::to_string(s) + ",";
    h.update_field(shape);
    h.update_field(d.unit);
    h.update_field(d.description);
    // Dimension names only where set, so content without them hashes as it
    // did before they existed.
    if (!d.dims.empty()) {
      std::string dims = "dims:";
      for (const auto& n : d.dims) dims += n + ",";
      h.update_field(dims);
    }
    // Values as their little-endian IEEE/two's-complement bytes (x86-64).
    if (d.kind == Dataset::Kind::Float64)
      h.update_field(std::string_view(reinterpret_cast<const char*>(d.f64.data()),
                                      d.f64.size() * sizeof(double)));
    else if (d.kind == Dataset::Kind::Bytes)
      h.update_field(
          std::string_view(reinterpret_cast<const char*>(d.bytes.data()), d.bytes.size()));
    else
      h.update_field(std::string_view(reinterpret_cast<const char*>(d.i64.data()),
                                      d.i64.size() * sizeof(std::int64_t)));
  }
  for (const auto& [name, value] : attributes_) {
    if (name == excluded_attribute) continue;
    h.update_field(name);
    h.update_field(value);
  }
  return h.hex_digest();
}

// ---------------------------------------------------------------- HDF5

namespace {

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

void silence_hdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

// Closes an HDF5 identifier on scope exit.
struct Handle {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id; }
};

void fail_if(bool bad, const std::string& what) {
  if (bad) throw ArtifactFileError(what);
}

// A variable-length UTF-8 string, as netCDF-4 and h5py write text (h5py
// reads it as str, where a fixed-length one comes back as bytes).
hid_t utf8_string_type() {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  return type;
}

std::atomic<bool> fixed_length_strings{false};

void write_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  if (fixed_length_strings) {  // the older form, for tests of reading it
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.empty() ? 1 : value.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    H5Tset_cset(type, H5T_CSET_UTF8);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::string buf = value.empty() ? std::string(1, '\0') : value;
    fail_if(attr < 0 || H5Awrite(attr, type, buf.data()) < 0, "cannot write attribute " + name);
    return;
  }
  Handle type(utf8_string_type(), H5Tclose);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  fail_if(attr < 0, "cannot create attribute " + name);
  const char* data = value.c_str();
  fail_if(H5Awrite(attr, type, &data) < 0, "cannot write attribute " + name);
}

// Reads a string attribute, variable-length or (older files) fixed-length;
// `fixed` (if given) is set when it is fixed-length.
std::string read_string_attribute(hid_t attr, bool* fixed = nullptr) {
  Handle type(H5Aget_type(attr), H5Tclose);
  fail_if(type < 0 || H5Tget_class(type) != H5T_STRING, "attribute is not a string");
  if (H5Tis_variable_str(type) > 0) {
    Handle space(H5Aget_space(attr), H5Sclose);
    fail_if(H5Sget_simple_extent_npoints(space) != 1, "string attribute is not a scalar");
    Handle mem(utf8_string_type(), H5Tclose);
    char* data = nullptr;
    fail_if(H5Aread(attr, mem, &data) < 0, "cannot read attribute");
    std::string out = data ? data : "";
    H5free_memory(data);
    return out;
  }
  if (fixed) *fixed = true;
  std::size_t n = H5Tget_size(type);
  std::string buf(n, '\0');
  Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem, n);
  H5Tset_strpad(mem, H5T_STR_NULLPAD);
  H5Tset_cset(mem, H5Tget_cset(type));
  fail_if(H5Aread(attr, mem, buf.data()) < 0, "cannot read attribute");
  auto end = buf.find('\0');
  if (end != std::string::npos) buf.resize(end);
  return buf;
}

std::map<std::string, std::string> read_all_string_attributes(hid_t obj, bool* fixed) {
  std::map<std::string, std::string> out;
  H5O_info_t info;
  fail_if(H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS) < 0, "cannot inspect object");
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    Handle attr(H5Aopen_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose);
    fail_if(attr < 0, "cannot open attribute");
    ssize_t len = H5Aget_name(attr, 0, nullptr);
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Aget_name(attr, static_cast<std::size_t>(len) + 1, name.data());
    out[name] = read_string_attribute(attr, fixed);
  }
  return out;
}

// A dataset's own attributes: its unit and description (the dimension-scale
// attributes HDF5 keeps beside them are read through H5DS).
std::string read_named_string_attribute(hid_t ds, const char* name, bool* fixed) {
  const htri_t exists = H5Aexists(ds, name);
  fail_if(exists < 0, std::string("cannot inspect attribute ") + name);
  if (exists == 0) return "";
  Handle attr(H5Aopen(ds, name, H5P_DEFAULT), H5Aclose);
  fail_if(attr < 0, std::string("cannot open attribute ") + name);
  return read_string_attribute(attr, fixed);
}

std::string leaf_name(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

herr_t scale_name_of(hid_t, unsigned, hid_t scale, void* op) {
  auto* out = static_cast<std::string*>(op);
  const ssize_t len = H5Iget_name(scale, nullptr, 0);
  if (len <= 0) return -1;
  std::string name(static_cast<std::size_t>(len), '\0');
  H5Iget_name(scale, name.data(), static_cast<std::size_t>(len) + 1);
  *out = leaf_name(name);
  return 1;  // the first scale of the axis names it
}

// The dimension names of `ds` ({} where it has none): its own leaf name for
// a coordinate (a dimension scale), else the scales attached to its axes.
std::vector<std::string> read_dims(hid_t ds, const std::string& name, int rank) {
  const htri_t is_scale = H5DSis_scale(ds);
  fail_if(is_scale < 0, "cannot inspect dataset " + name);
  if (is_scale > 0) {
    fail_if(rank != 1, "dimension scale " + name + " is not 1-D");
    return {leaf_name(name)};
  }
  std::vector<std::string> dims;
  for (int axis = 0; axis < rank; ++axis) {
    const int n = H5DSget_num_scales(ds, static_cast<unsigned>(axis));
    if (n <= 0) continue;
    std::string dim;
    int idx = 0;
    fail_if(H5DSiterate_scales(ds, static_cast<unsigned>(axis), &idx, scale_name_of, &dim) < 0 ||
                dim.empty(),
            "cannot read the dimension scales of " + name);
    dims.push_back(dim);
  }
  fail_if(!dims.empty() && dims.size() != static_cast<std::size_t>(rank),
          "dataset " + name + " has dimension scales on some axes only");
  return dims;
}

// Makes every coordinate a dimension scale and attaches it to the axes that
// name it, after checking that the dimension names hold together.
void write_dimension_scales(hid_t file, const ArtifactData& data) {
  for (const auto& [name, d] : data.datasets()) {
    if (d.dims.empty()) continue;
    const std::string leaf = leaf_name(name);
    if (d.dims.size() == 1 && d.dims[0] == leaf) {
      Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
      fail_if(ds < 0 || H5DSset_scale(ds, leaf.c_str()) < 0,
              "cannot make " + name + " a dimension scale");
    }
  }
  for (const auto& [name, d] : data.datasets()) {
    if (d.dims.empty()) continue;
    if (d.dims.size() == 1 && d.dims[0] == leaf_name(name)) continue;
    Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
    fail_if(ds < 0, "cannot open dataset " + name);
    for (std::size_t axis = 0; axis < d.dims.size(); ++axis) {
      const std::string coord = coordinate_name(name, d.dims[axis]);
      const bool ok = data.has(coord) && data.dataset(coord).dims.size() == 1 &&
                      data.dataset(coord).dims[0] == d.dims[axis] &&
                      data.dataset(coord).shape.size() == 1 &&
                      data.dataset(coord).shape[0] == d.shape[axis];
      fail_if(!ok, "dataset " + name + ": dimension '" + d.dims[axis] + "' needs the coordinate " +
                       coord + " (1-D, " + std::to_string(d.shape[axis]) + " values, dims {" +
                       d.dims[axis] + "})");
      Handle scale(H5Dopen2(file, coord.c_str(), H5P_DEFAULT), H5Dclose);
      fail_if(scale < 0 || H5DSattach_scale(ds, scale, static_cast<unsigned>(axis)) < 0,
              "cannot attach " + coord + " to " + name);
    }
  }
}

struct VisitState {
  ArtifactData* data;
  std::string error;
  std::size_t file_bytes = 0;  // no dataset of a contiguous, uncompressed file is larger
  bool fixed_strings = false;  // an older file's form seen (fixed-length strings, "unit")
};

herr_t visit_object(hid_t root, const char* name, const H5O_info_t* info, void* op) {
  auto* st = static_cast<VisitState*>(op);
  if (info->type != H5O_TYPE_DATASET) return 0;
  try {
    Handle ds(H5Dopen2(root, name, H5P_DEFAULT), H5Dclose);
    fail_if(ds < 0, std::string("cannot open dataset ") + name);
    Handle space(H5Dget_space(ds), H5Sclose);
    int rank = H5Sget_simple_extent_ndims(space);
    fail_if(rank < 0, std::string("bad dataspace in ") + name);
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    std::uint64_t n = 1;
    for (auto d : dims) {
      fail_if(d > 0 && n > st->file_bytes / d,
              std::string("dataset ") + name + " claims more values than the file holds");
      n *= d;
    }
    Handle type(H5Dget_type(ds), H5Tclose);
    const std::size_t element = H5Tget_size(type);
    fail_if(element == 0 || n > st->file_bytes / element,
            std::string("dataset ") + name + " claims more bytes than the file holds");
    std::map<std::string, std::string> attrs;
    // "units", as CF and xarray name it; older files called it "unit".
    if (H5Aexists(ds, "units") > 0) {
      attrs["unit"] = read_named_string_attribute(ds, "units", &st->fixed_strings);
    } else {
      attrs["unit"] = read_named_string_attribute(ds, "unit", &st->fixed_strings);
      st->fixed_strings = true;
    }
    attrs["description"] = read_named_string_attribute(ds, "description", &st->fixed_strings);
    std::vector<std::string> dim_names = read_dims(ds, name, rank);
    std::vector<std::uint64_t> shape(dims.begin(), dims.end());
    bool scalar = rank == 0;
    if (H5Tget_class(type) == H5T_FLOAT) {
      std::vector<double> v(n);
      fail_if(n > 0 && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0,
              std::string("cannot read dataset ") + name);
      if (scalar)
        st->data->put_scalar(name, v.at(0), attrs["unit"], attrs["description"]);
      else
        st->data->put(name, std::move(v), attrs["unit"], attrs["description"], shape);
    } else if (H5Tget_class(type) == H5T_INTEGER && H5Tget_size(type) == 1 &&
               attrs["unit"] == "bytes") {
      std::vector<std::uint8_t> v(n);
      fail_if(n > 0 && H5Dread(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0,
              std::string("cannot read dataset ") + name);
      st->data->put_bytes(name, std::move(v), attrs["description"]);
    } else if (H5Tget_class(type) == H5T_INTEGER) {
      std::vector<std::int64_t> v(n);
      fail_if(n > 0 && H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0,
              std::string("cannot read dataset ") + name);
      if (scalar)
        st->data->put_scalar_int(name, v.at(0), attrs["unit"], attrs["description"]);
      else
        st->data->put_int(name, std::move(v), attrs["unit"], attrs["description"], shape);
    } else {
      fail_if(true, std::string("dataset of unsupported type: ") + name);
    }
    if (!dim_names.empty()) st->data->set_dims(name, std::move(dim_names));
  } catch (const std::exception& e) {
    st->error = e.what();
    return -1;
  }
  return 0;
}

}  // namespace

namespace {

// The user block: HDF5 reserves the first 512 bytes for the application and
// looks for its superblock at 512; we keep our header there.
constexpr std::size_t kUserBlock = 512;
constexpr char kMagic[] = "granudrag artifact file 1\n";
constexpr unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

// The exact header for `body`: the magic line, the SHA-256 and the length
// of the bytes after the block, zero padding.
std::array<std::uint8_t, kUserBlock> header_for(const std::uint8_t* body, std::size_t n) {
  Sha256 h;
  h.update(body, n);
  const std::string text =
      std::string(kMagic) + "sha256 " + h.hex_digest() + "\nbytes " + std::to_string(n) + "\n";
  std::array<std::uint8_t, kUserBlock> out{};
  std::memcpy(out.data(), text.data(), text.size());
  return out;
}

std::string system_reason() {
  return std::strerror(errno);
}

std::vector<std::uint8_t> read_whole_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ArtifactFileError("cannot open " + path + ": " + system_reason());
  std::vector<std::uint8_t> out;
  struct stat st {};
  if (::fstat(fd, &st) == 0 && st.st_size > 0) out.reserve(static_cast<std::size_t>(st.st_size));
  std::uint8_t buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fd, buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      const std::string why = system_reason();
      ::close(fd);
      throw ArtifactFileError("cannot read " + path + ": " + why);
    }
    if (r == 0) break;
    out.insert(out.end(), buf, buf + r);
  }
  ::close(fd);
  return out;
}

// Checks the header; returns false for a file without one (an older
// artifact, its HDF5 signature at byte 0), throws for a damaged one.
bool verify_header(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  const std::size_t magic_len = sizeof kMagic - 1;
  const bool has_magic =
      bytes.size() >= magic_len && std::memcmp(bytes.data(), kMagic, magic_len) == 0;
  const bool hdf5_at_block =
      bytes.size() >= kUserBlock + sizeof kHdf5Signature &&
      std::memcmp(bytes.data() + kUserBlock, kHdf5Signature, sizeof kHdf5Signature) == 0;
  if (has_magic || hdf5_at_block) {
    if (bytes.size() < kUserBlock)
      throw ArtifactFileError(what + ": truncated inside its checksum block");
    const auto expected = header_for(bytes.data() + kUserBlock, bytes.size() - kUserBlock);
    if (std::memcmp(bytes.data(), expected.data(), kUserBlock) != 0)
      throw ArtifactFileError(what +
                              ": its bytes do not match the SHA-256 in its header (damaged or "
                              "truncated)");
    return true;
  }
  if (bytes.size() >= sizeof kHdf5Signature &&
      std::memcmp(bytes.data(), kHdf5Signature, sizeof kHdf5Signature) == 0)
    return false;
  throw ArtifactFileError(what +
                          ": not a granudrag artifact (no checksum block, no HDF5 "
                          "signature)");
}

// A file access property list that keeps the file in memory, optionally
// opened from the HDF5 part of `file` (the bytes after our header, or all of
// an older file's).
hid_t memory_fapl(const std::vector<std::uint8_t>* file, bool with_header = true) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  fail_if(fapl < 0, "cannot create a file access list");
  H5Pset_fapl_core(fapl, 1 << 20, 0);  // no backing store: nothing touches the disk
  if (file) {
    const std::size_t skip = with_header ? kUserBlock : 0;
    H5Pset_file_image(fapl, const_cast<std::uint8_t*>(file->data() + skip), file->size() - skip);
  }
  return fapl;
}

std::atomic<unsigned long> image_counter{0};

FileWriter& file_writer() {
  static FileWriter w = [](int fd, const void* data, std::size_t n) {
    return ::write(fd, data, n);
  };
  return w;
}

std::string image_name() {
  return "granudrag-artifact-image-" + std::to_string(image_counter.fetch_add(1));
}

}  // namespace

std::vector<std::uint8_t> artifact_file_bytes(const ArtifactData& data) {
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  silence_hdf5();
  const std::string path = image_name();
  std::vector<std::uint8_t> image;
  {
    // Creation property lists with timestamps off: equal content, equal bytes.
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    H5Pset_obj_track_times(fcpl, 0);
    Handle fapl(memory_fapl(nullptr), H5Pclose);
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl), H5Fclose);
    fail_if(file < 0, "cannot create an HDF5 file in memory");
    Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    H5Pset_create_intermediate_group(lcpl, 1);
    H5Pset_char_encoding(lcpl, H5T_CSET_UTF8);
    Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
    H5Pset_obj_track_times(gcpl, 0);
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_obj_track_times(dcpl, 0);

    // Groups first (sorted), so that intermediate groups carry no timestamps.
    std::map<std::string, bool> groups;
    for (const auto& [name, d] : data.datasets()) {
      (void)d;
      for (std::size_t p = name.find('/'); p != std::string::npos; p = name.find('/', p + 1))
        groups[name.substr(0, p)] = true;
    }
    for (const auto& [g, unused] : groups) {
      (void)unused;
      Handle grp(H5Gcreate2(file, g.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose);
      fail_if(grp < 0, "cannot create group " + g);
    }
    for (const auto& [name, d] : data.datasets()) {
      bool scalar = d.shape.empty();
      std::vector<hsize_t> dims(d.shape.begin(), d.shape.end());
      Handle space(scalar ? H5Screate(H5S_SCALAR)
                          : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                   H5Sclose);
      hid_t file_type = d.kind == Dataset::Kind::Float64 ? H5T_IEEE_F64LE
                        : d.kind == Dataset::Kind::Int64 ? H5T_STD_I64LE
                                                         : H5T_STD_U8LE;
      hid_t mem_type = d.kind == Dataset::Kind::Float64 ? H5T_NATIVE_DOUBLE
                       : d.kind == Dataset::Kind::Int64 ? H5T_NATIVE_INT64
                                                        : H5T_NATIVE_UINT8;
      Handle ds(H5Dcreate2(file, name.c_str(), file_type, space, lcpl, dcpl, H5P_DEFAULT),
                H5Dclose);
      fail_if(ds < 0, "cannot create dataset " + name);
      const void* buf = d.kind == Dataset::Kind::Float64 ? static_cast<const void*>(d.f64.data())
                        : d.kind == Dataset::Kind::Int64 ? static_cast<const void*>(d.i64.data())
                                                         : static_cast<const void*>(d.bytes.data());
      if (d.size() > 0)
        fail_if(H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0,
                "cannot write dataset " + name);
      write_string_attribute(ds, fixed_length_strings ? "unit" : "units", d.unit);
      write_string_attribute(ds, "description", d.description);
    }
    write_dimension_scales(file, data);
    for (const auto& [name, value] : data.attributes()) write_string_attribute(file, name, value);
    fail_if(H5Fflush(file, H5F_SCOPE_GLOBAL) < 0, "cannot flush the HDF5 image");
    const ssize_t size = H5Fget_file_image(file, nullptr, 0);
    fail_if(size <= 0, "cannot size the HDF5 image");
    image.resize(kUserBlock + static_cast<std::size_t>(size));
    fail_if(
        H5Fget_file_image(file, image.data() + kUserBlock, static_cast<std::size_t>(size)) != size,
        "cannot copy the HDF5 image");
  }
  // The header in front: HDF5 readers find the superblock at 512 and treat
  // what precedes it as a user block, so h5dump and h5py read the file as is.
  const auto header = header_for(image.data() + kUserBlock, image.size() - kUserBlock);
  std::memcpy(image.data(), header.data(), kUserBlock);
  return image;
}

void set_fixed_length_strings_for_testing(bool fixed) {
  fixed_length_strings = fixed;
}

void set_file_writer_for_testing(FileWriter writer) {
  file_writer() = writer ? std::move(writer) : [](int fd, const void* data, std::size_t n) {
    return ::write(fd, data, n);
  };
}

void write_artifact_file(const std::string& path, const ArtifactData& data) {
  const std::vector<std::uint8_t> bytes = artifact_file_bytes(data);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw ArtifactFileError("cannot create " + path + ": " + system_reason());
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = file_writer()(fd, bytes.data() + done, bytes.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = w < 0 ? system_reason() : "no progress";
      ::close(fd);
      throw ArtifactFileError("cannot write " + path + ": " + why);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    const std::string why = system_reason();
    ::close(fd);
    throw ArtifactFileError("cannot write " + path + ": " + why);
  }
  if (::close(fd) != 0) throw ArtifactFileError("cannot write " + path + ": " + system_reason());
}

namespace {

// Parses the HDF5 part of `bytes`; the caller holds hdf5_mutex().
ArtifactData parse_locked(const std::vector<std::uint8_t>& bytes, bool with_header,
                          const std::string& what, bool attributes_only,
                          bool* fixed_strings = nullptr) {
  silence_hdf5();
  ArtifactData data;
  Handle fapl(memory_fapl(&bytes, with_header), H5Pclose);
  Handle file(H5Fopen(image_name().c_str(), H5F_ACC_RDONLY, fapl), H5Fclose);
  fail_if(file < 0, "cannot open " + what + " as HDF5 (truncated or not an artifact)");
  bool fixed = false;
  for (const auto& [k, v] : read_all_string_attributes(file, &fixed)) data.set_attribute(k, v);
  if (fixed_strings) *fixed_strings = fixed;
  if (attributes_only) return data;
  VisitState st{&data, {}, bytes.size()};
  herr_t rc = H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, visit_object, &st, H5O_INFO_BASIC);
  fail_if(rc < 0, what + ": " + (st.error.empty() ? "cannot walk the file" : st.error));
  if (fixed_strings) *fixed_strings = fixed || st.fixed_strings;
  return data;
}

// An older file has no checksum to vouch for it, and libhdf5 may crash on a
// damaged one: parse it first in a child process, where a crash takes only
// the child down. The parent holds hdf5_mutex() across fork(), so no other
// thread of it is inside HDF5 when the child's copy of the library starts.
void parse_in_child_first(const std::vector<std::uint8_t>& bytes, const std::string& what,
                          bool attributes_only) {
  const pid_t pid = ::fork();
  if (pid < 0) throw ArtifactFileError(what + ": cannot fork to check it: " + system_reason());
  if (pid == 0) {
    // The child only parses: a crash must end it with its signal, not in a
    // handler of the parent's (a fuzzer's or a sanitizer's report).
    for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::signal(sig, SIG_DFL);
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
    __sanitizer_set_death_callback(nullptr);
#endif
#endif
    int rc = 1;
    try {
      parse_locked(bytes, false, what, attributes_only);
      rc = 0;
    } catch (...) {
    }
    ::_exit(rc);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw ArtifactFileError(what + ": cannot wait for its check");
  if (WIFSIGNALED(status))
    throw ArtifactFileError(what +
                            ": an artifact without a checksum block that crashes the HDF5 "
                            "parser (signal " +
                            std::to_string(WTERMSIG(status)) + "): damaged");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw ArtifactFileError("cannot open " + what +
                            " as HDF5 (an artifact without a checksum block; damaged)");
}

ArtifactData parse_checked(const std::vector<std::uint8_t>& bytes, const std::string& what,
                           bool* current, bool attributes_only) {
  const bool checked = verify_header(bytes, what);
  std::lock_guard<std::mutex> lock(hdf5_mutex());
  if (!checked) parse_in_child_first(bytes, what, attributes_only);
  bool fixed_strings = false;
  ArtifactData data = parse_locked(bytes, checked, what, attributes_only, &fixed_strings);
  if (current) *current = checked && !fixed_strings;
  return data;
}

}  // namespace

ArtifactData parse_artifact_bytes(const std::vector<std::uint8_t>& bytes, const std::string& what,
                                  bool* current) {
  return parse_checked(bytes, what, current, false);
}

ArtifactData read_artifact_file(const std::string& path, bool* current) {
  return parse_checked(read_whole_file(path), path, current, false);
}

std::map<std::string, std::string> read_artifact_attributes(const std::string& path) {
  return parse_checked(read_whole_file(path), path, nullptr, true).attributes();
}

}  // namespace granudrag::io
