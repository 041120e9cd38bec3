// `granudrag export ARTIFACT --format xyz|vtk [--out FILE]`: a file a
// particle or field viewer reads, written from a cached artifact, values
// printed round-trip exact (%.17g):
//   xyz  extended XYZ of the particles (OVITO, ASE): one frame per snapshot
//        of a frames artifact, else the state of a drag (final_state),
//        equilibrate / pack (state) or contacts (particles) artifact. The
//        box and its periodicity are in the Lattice/pbc header (x periodic,
//        y bounded by the walls; Origin = the box's lower corner); columns
//        species (Sm small, La large, W wall, In intruder: element symbols,
//        which ASE requires), pos (z = 0), radius, and where stored velo,
//        spin (omega) and force.
//   vtk  legacy VTK: the contact network of a contacts artifact as line
//        cells (an unstructured grid, which meshio reads as well as
//        ParaView) from r_i to r_i - branch (so that a contact across the
//        periodic boundary stays short) with fn, ft, overlap and sliding per
//        line (ParaView, meshio); or the grids of a stress or fit artifact
//        (every field of dims [y, x] over its group's x, y) as a rectilinear grid.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "io/artifact_file.h"
#include "pipeline/store.h"

namespace granudrag::cli {

namespace {

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

const char* species_symbol(std::int64_t species, std::int64_t kind) {
  if (kind == 1) return "W";
  return species == 0 ? "Sm" : species == 1 ? "La" : "In";
}

// One frame of particles: positions and what else the artifact stores.
struct Frame {
  const double *x = nullptr, *y = nullptr, *vx = nullptr, *vy = nullptr, *omega = nullptr,
               *fx = nullptr, *fy = nullptr;
  double time = NAN;
};

std::string write_xyz(const io::ArtifactData& a) {
  std::string p;
  for (const char* prefix : {"final_state/", "state/", "particles/", ""})
    if (a.has(std::string(prefix) + "x") && a.has(std::string(prefix) + "radius")) {
      p = prefix;
      break;
    }
  if (!a.has(p + "x") || !a.has(p + "radius"))
    throw std::invalid_argument(
        "no particles in this artifact (xyz needs a frames, drag, equilibrate, pack or contacts "
        "artifact)");
  const std::vector<double>& radius = a.f64(p + "radius");
  const std::size_t n = radius.size();
  const std::vector<std::int64_t>& species = a.i64(p + "species");
  const std::vector<std::int64_t>& kind = a.i64(p + "kind");
  const double lx = a.has(p + "lx") ? a.scalar(p + "lx") : a.scalar("lx");
  const double ly = a.has(p + "ly") ? a.scalar(p + "ly") : a.scalar("ly");
  auto column = [&](const std::string& name) -> const double* {
    return a.has(p + name) && a.f64(p + name).size() == n ? a.f64(p + name).data() : nullptr;
  };
  std::vector<Frame> frames;
  const std::vector<double>& xs = a.f64(p + "x");
  const std::vector<double>& ys = a.f64(p + "y");
  const std::size_t count = xs.size() / n;
  for (std::size_t f = 0; f < count; ++f) {
    Frame fr;
    fr.x = xs.data() + f * n;
    fr.y = ys.data() + f * n;
    if (count == 1) {
      fr.vx = column("vx");
      fr.vy = column("vy");
      fr.omega = column("omega");
      fr.fx = column("fx");
      fr.fy = column("fy");
    }
    std::string tname = p + "time";
    if (!a.has(tname) && p == "particles/") tname = "time";
    if (a.has(tname)) fr.time = a.f64(tname).size() == count ? a.f64(tname)[f] : a.scalar(tname);
    frames.push_back(fr);
  }
  std::ostringstream out;
  for (const Frame& fr : frames) {
    std::string props = "species:S:1:pos:R:3:radius:R:1";
    if (fr.vx && fr.vy) props += ":velo:R:3";
    if (fr.omega) props += ":spin:R:1";
    if (fr.fx && fr.fy) props += ":force:R:3";
    out << n << "\n"
        << "Lattice=\"" << num(lx) << " 0 0 0 " << num(ly) << " 0 0 0 1\" Origin=\""
        << num(-0.5 * lx) << " " << num(-0.5 * ly) << " 0\" Properties=" << props
        << " pbc=\"T F F\"";
    if (!std::isnan(fr.time)) out << " Time=" << num(fr.time);
    out << "\n";
    for (std::size_t i = 0; i < n; ++i) {
      out << species_symbol(species[i], kind[i]) << " " << num(fr.x[i]) << " " << num(fr.y[i])
          << " 0 " << num(radius[i]);
      if (fr.vx && fr.vy) out << " " << num(fr.vx[i]) << " " << num(fr.vy[i]) << " 0";
      if (fr.omega) out << " " << num(fr.omega[i]);
      if (fr.fx && fr.fy) out << " " << num(fr.fx[i]) << " " << num(fr.fy[i]) << " 0";
      out << "\n";
    }
  }
  return out.str();
}

void scalars(std::ostringstream& out, const std::string& name, const std::vector<double>& v) {
  out << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
  for (double x : v) out << num(x) << "\n";
}

std::string write_contacts_vtk(const io::ArtifactData& a) {
  const std::vector<std::int64_t>& ci = a.i64("contacts/i");
  const std::vector<double>& bx = a.f64("contacts/branch_x");
  const std::vector<double>& by = a.f64("contacts/branch_y");
  const std::vector<double>& x = a.f64("particles/x");
  const std::vector<double>& y = a.f64("particles/y");
  const std::size_t m = ci.size();
  std::ostringstream out;
  out << "# vtk DataFile Version 3.0\ngranudrag contact network: a line from r_i to r_i - branch "
         "per contact (forces on i from j, k_n d)\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << 2 * m << " double\n";
  for (std::size_t k = 0; k < m; ++k) {
    const auto i = static_cast<std::size_t>(ci[k]);
    out << num(x[i]) << " " << num(y[i]) << " 0\n"
        << num(x[i] - bx[k]) << " " << num(y[i] - by[k]) << " 0\n";
  }
  out << "CELLS " << m << " " << 3 * m << "\n";
  for (std::size_t k = 0; k < m; ++k) out << "2 " << 2 * k << " " << 2 * k + 1 << "\n";
  out << "CELL_TYPES " << m << "\n";
  for (std::size_t k = 0; k < m; ++k) out << "3\n";  // VTK_LINE
  out << "CELL_DATA " << m << "\n";
  for (const char* f : {"fn", "ft", "overlap"})
    scalars(out, f, a.f64(std::string("contacts/") + f));
  std::vector<double> sliding, ids_i, ids_j;
  for (std::int64_t s : a.i64("contacts/sliding")) sliding.push_back(static_cast<double>(s));
  for (std::int64_t v : a.i64("contacts/i")) ids_i.push_back(static_cast<double>(v));
  for (std::int64_t v : a.i64("contacts/j")) ids_j.push_back(static_cast<double>(v));
  scalars(out, "sliding", sliding);
  scalars(out, "i", ids_i);
  scalars(out, "j", ids_j);
  return out.str();
}

// Every [y, x] field (dims {y, x}) of `a` on one rectilinear grid: the x, y
// coordinates of each field's group, which must be the same for all.
std::string write_grid_vtk(const io::ArtifactData& a) {
  const std::vector<double>* gx = nullptr;
  const std::vector<double>* gy = nullptr;
  std::vector<std::string> fields;
  for (const auto& [name, d] : a.datasets()) {
    if (d.kind != io::Dataset::Kind::Float64 || d.dims != std::vector<std::string>{"y", "x"})
      continue;
    const auto& x = a.f64(io::coordinate_name(name, "x"));
    const auto& y = a.f64(io::coordinate_name(name, "y"));
    if (!gx) {
      gx = &x;
      gy = &y;
    } else if (x != *gx || y != *gy) {
      throw std::invalid_argument("the [y, x] fields lie on different grids (" + name + ")");
    }
    fields.push_back(name);
  }
  if (fields.empty()) throw std::invalid_argument("no [y, x] fields (dims y, x)");
  std::ostringstream out;
  out << "# vtk DataFile Version 3.0\ngranudrag stress grids (k_n; m/d^2 for density), x and y "
         "in d relative to the intruder pair\nASCII\nDATASET RECTILINEAR_GRID\n";
  out << "DIMENSIONS " << gx->size() << " " << gy->size() << " 1\n";
  out << "X_COORDINATES " << gx->size() << " double\n";
  for (double v : *gx) out << num(v) << "\n";
  out << "Y_COORDINATES " << gy->size() << " double\n";
  for (double v : *gy) out << num(v) << "\n";
  out << "Z_COORDINATES 1 double\n0\n";
  out << "POINT_DATA " << gx->size() * gy->size() << "\n";
  for (const auto& name : fields) {
    std::string vtk_name = name;
    for (char& c : vtk_name)
      if (c == '/') c = '.';
    scalars(out, vtk_name, a.f64(name));  // [y, x] row-major: x fastest, as VTK orders points
  }
  return out.str();
}

}  // namespace

int cmd_export(std::ostream& msg, const ExportOptions& o) {
  pipeline::ArtifactStore store(pipeline::ArtifactStore::default_root(o.cache));
  auto path = store.find(o.artifact);
  if (!path) {
    std::cerr << "granudrag export: no artifact matches '" << o.artifact << "' (a path, or a key "
              << "or unique key prefix of at least 6 characters in " << store.root().string()
              << ")\n";
    return kExitUsage;
  }
  const io::ArtifactData a = io::read_artifact_file(path->string());
  std::string text, suffix;
  try {
    if (o.format == "xyz") {
      text = write_xyz(a);
      suffix = ".xyz";
    } else if (a.has("contacts/i")) {
      text = write_contacts_vtk(a);
      suffix = ".vtk";
    } else if (std::any_of(a.datasets().begin(), a.datasets().end(), [](const auto& kv) {
                 return kv.second.dims == std::vector<std::string>{"y", "x"};
               })) {
      text = write_grid_vtk(a);
      suffix = ".vtk";
    } else {
      throw std::invalid_argument(
          "nothing to write as VTK (vtk needs a contacts, stress or fit artifact)");
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "granudrag export: " << path->string() << ": " << e.what() << "\n";
    return kExitUsage;
  }
  const std::string stem = path->stem().string().substr(0, 16);
  const std::string target =
      o.out.empty() ? path->parent_path().filename().string() + "-" + stem + suffix : o.out;
  pipeline::write_file_atomically(target, text);
  msg << "granudrag: wrote " << target << "\n";
  return kExitOk;
}

}  // namespace granudrag::cli
