// Uniform Cartesian grid description shared by the coarse-grained DEM stress
// (coarse_grain.h) and the reconstructed Airy field (airy_fit.h), so that the
// two fields can be put on the same nodes and compared point by point.
// Units: lengths in d.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace granudrag::analysis {

/// Node (i, j) at (x0 + i hx, y0 + j hy), i = 0..nx-1, j = 0..ny-1; values
/// are stored row-major, index j * nx + i.
struct Grid2D {
  double x0 = 0.0, y0 = 0.0, hx = 1.0, hy = 1.0;
  int nx = 0, ny = 0;
  double x(int i) const { return x0 + i * hx; }
  double y(int j) const { return y0 + j * hy; }
  std::size_t size() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
};

// The stress field's grid over a box lx wide (periodic in x) with walls at
// y = +-ly/2: nodes at spacing ~h across the whole width (an integer count,
// so the grid is periodic too), and over y out to the kernel's cut-off rc
// beyond the walls, symmetric about y = 0 with a node on it; d.
inline Grid2D stress_grid(double lx, double ly, double h, double rc) {
  Grid2D g;
  g.nx = std::max<int>(1, static_cast<int>(std::lround(lx / h)));
  g.hx = lx / g.nx;
  g.x0 = -0.5 * lx + 0.5 * g.hx;
  const int half_ny = static_cast<int>(std::ceil((0.5 * ly + rc) / h));
  g.ny = 2 * half_ny + 1;
  g.hy = h;
  g.y0 = -half_ny * h;
  return g;
}

}  // namespace granudrag::analysis
