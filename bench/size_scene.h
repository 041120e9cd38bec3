// The paper's set-up at N disks (phi = 0.80, aspect ratio 1.5, two
// intruders D = 10 d, Delta = 20 d), the box from the size model (App. A,
// model::solve_system_size, as the size stage does), and the packing
// parameters the benchmarks use for it. Shared by bench_scaling and
// bench_lammps --scaling, so that both time the same boxes.
#pragma once

#include <cstdint>

#include "dem/dem.h"
#include "model/system_size.h"

namespace granudrag::bench {

inline dem::Scene size_model_scene(std::int64_t n) {
  model::SystemSizeInput in;
  in.N = n;
  const model::SystemSize size = model::solve_system_size(in);
  dem::Scene scene;
  scene.lx = size.Lx;
  scene.ly = size.Ly;
  scene.n_small = size.n_small;
  scene.n_large = size.n_large;
  return scene;
}

inline dem::PackParams size_model_packing() {
  dem::PackParams pp;
  pp.target_phi = 0.80;
  pp.phi_tolerance = 2e-3;  // integer counts in a small box
  return pp;
}

}  // namespace granudrag::bench
