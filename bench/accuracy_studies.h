// The studies of bench_accuracy (docs/accuracy.md), one file each:
//   accuracy_timestep.cpp     1  time step (a-c)
//   accuracy_yield.cpp        1d F_Y against the time step, 5 the yield search
//   accuracy_runlength.cpp    2  run length
//   accuracy_coarsegrain.cpp  3  coarse-grained stress
//   accuracy_airy.cpp         4  Fourier order and the Airy reconstruction
// and bench_accuracy.cpp (the options and main). Shared here: the options,
// and the stress frames, grids and regions studies 3 and 4 both use.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "accuracy_util.h"
#include "analysis/airy_fit.h"
#include "analysis/airy_fourier.h"
#include "analysis/airy_stress.h"
#include "analysis/bipolar.h"
#include "analysis/coarse_grain.h"
#include "analysis/steady.h"
#include "dem/collision.h"
#include "dem/dem.h"
#include "dem/rng.h"
#include "model/parameters.h"
#include "pipeline/dem_bridge.h"

namespace fs = std::filesystem;
using namespace granudrag;
using bench::CacheReader;
using bench::CsvTable;
using bench::fmt;
using bench::observed_order;
using bench::PlotSeries;
using bench::WallTimer;

namespace granudrag::bench::accuracy {

struct Options {
  bool quick = false;
  fs::path out = "out/accuracy";
  fs::path cache = "cache";
  std::string only;      // run one study ("" = all)
  fs::path scene_cache;  // cache of configs/convergence.yaml (study 1c; "" = skipped)
  fs::path yield_cache;  // cache of configs/convergence-yield.yaml (study 1d; "" = skipped)
};

inline std::string order_text(double p) {
  return std::isfinite(p) ? fmt(p, 2) : "n/a";
}

// --------------------------------------------------- 3. coarse-grained stress

inline double wrap_x(double x, double lx) {
  return x - lx * std::floor((x + 0.5 * lx) / lx);
}

// One frame in the form the stress stage feeds to the coarse-grainer: x
// shifted so the upper intruder sits at x = 0, intruder contacts integrated
// only from the disk centre to the contact point (pipeline/stages/stress.cpp).
struct Frame {
  std::vector<double> px, py;
  std::vector<analysis::Contact> contacts;
  dem::State state;
  analysis::ParticleArrays arrays() const { return {px, py, state.vx, state.vy, state.mass}; }
};

inline Frame frame_of(const dem::Simulation& sim) {
  Frame f;
  f.state = sim.state();
  const dem::State& st = f.state;
  const std::size_t n = st.size();
  const double shift = st.x[n - 1];
  f.px.resize(n);
  f.py = st.y;
  for (std::size_t i = 0; i < n; ++i) f.px[i] = wrap_x(st.x[i] - shift, st.lx);
  f.contacts = pipeline::coarse_grain_contacts(st, sim.contacts(), true);
  return f;
}

// The fit stage's comparison region (analysis::comparison_region) with the
// schema's fit.region_half_size and fit.surface_band.
inline double schema_real(const std::string& key) {
  return std::get<double>(model::paper_schema().find(key)->default_value);
}
inline std::vector<int> region_mask(const analysis::Grid2D& g, double Delta, double D) {
  return analysis::comparison_region(g, analysis::Bipolar(Delta, D),
                                     schema_real("fit.region_half_size"),
                                     schema_real("fit.surface_band"));
}
using analysis::relative_l2;
using analysis::stress_grid;

struct StressComponents {
  std::vector<double> xx, xy, yy;  // symmetric total stress per node, k_n
};

inline StressComponents components(const analysis::CoarseGrainedField& f) {
  StressComponents s;
  for (std::size_t k = 0; k < f.points.size(); ++k) {
    const analysis::CartesianStress t = f.total(k);
    s.xx.push_back(t.xx);
    s.xy.push_back(t.xy);
    s.yy.push_back(t.yy);
  }
  return s;
}

// Bilinear interpolation of a grid field at (x, y), periodic in x (the grid spans the width).
inline double bilinear(const analysis::Grid2D& g, const std::vector<double>& v, double x,
                       double y) {
  double u = (x - g.x0) / g.hx;
  u -= g.nx * std::floor(u / g.nx);
  const int i0 = static_cast<int>(std::floor(u)) % g.nx, i1 = (i0 + 1) % g.nx;
  const double fu = u - std::floor(u);
  const double w = (y - g.y0) / g.hy;
  const int j0 = std::clamp(static_cast<int>(std::floor(w)), 0, g.ny - 2);
  const double fw = w - j0;
  auto at = [&](int i, int j) { return v[static_cast<std::size_t>(j) * g.nx + i]; };
  return (1 - fu) * (1 - fw) * at(i0, j0) + fu * (1 - fw) * at(i1, j0) +
         (1 - fu) * fw * at(i0, j0 + 1) + fu * fw * at(i1, j0 + 1);
}

// The stress artifact of the stress_fields experiment: the cached one with
// the most seeds x frames.
inline std::optional<fs::path> find_stress_artifact(const CacheReader& cache) {
  std::optional<fs::path> best;
  double best_n = 0;
  for (const auto& path : cache.artifacts("stress")) {
    const auto s = CacheReader::json_attribute(path, "granudrag_manifest");
    if (!s.is_object() || !s.contains("params")) continue;
    const auto& p = s["params"];
    const double n = p.value("stress.seeds", 0.0) * p.value("stress.frames", 0.0);
    if (n > best_n) {
      best_n = n;
      best = path;
    }
  }
  return best;
}

// Scene and dynamics of a cached drag run, from its manifest and artifact.

void study_timestep(const Options& o);
void study_timestep_scene(const Options& o);
void study_yield_timestep(const Options& o);
void study_runlength(const Options& o, const CacheReader& cache);
void study_coarsegrain(const Options& o, const CacheReader& cache);
void study_airy(const Options& o, const CacheReader& cache);
void study_yield(const Options& o, const CacheReader& cache);

}  // namespace granudrag::bench::accuracy
