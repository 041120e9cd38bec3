// Packing by random placement and FIRE minimisation (see pack.h).
//
// FIRE here: unit masses, semi-implicit Euler, N_min = 5, f_inc = 1.1,
// f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99. Forces are gathered per
// disk through the same half list as the simulation; the global sums
// (power, norms) run serially in id order, so a packing is independent of
// everything but the scene and the seed.
#include "dem/pack.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "dem/neighbor.h"
#include "dem/rng.h"

namespace granudrag::dem {

namespace {

constexpr double kClosePacking = 0.9068996821171089;  // pi / (2 sqrt 3)

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct Bed {
  std::int32_t n = 0;  // disks (mobile first, then wall)
  std::int32_t n_mobile = 0;
  double lx = 0, half_lx = 0;
  std::vector<double> x, y, r;
  std::vector<std::uint8_t> fixed;
  std::vector<double> ix, iy, ir;  // intruders
};

// Harmonic overlap forces on the mobile disks; returns the largest overlap.
double overlap_forces(const Bed& b, const HalfList& list, std::vector<double>& pfx,
                      std::vector<double>& pfy, std::vector<double>& fx, std::vector<double>& fy,
                      double& energy) {
  double max_ov = 0.0;
  energy = 0.0;
  pfx.resize(list.pairs());
  pfy.resize(list.pairs());
  for (std::int32_t i = 0; i < b.n; ++i) {
    for (std::int32_t q = list.row_start[i]; q < list.row_start[i + 1]; ++q) {
      const std::int32_t j = list.nbr[q];
      const double dx = minimum_image(b.x[i] - b.x[j], b.lx, b.half_lx), dy = b.y[i] - b.y[j];
      const double rc = b.r[i] + b.r[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= rc * rc) {
        pfx[q] = pfy[q] = 0.0;
        continue;
      }
      const double rr = std::sqrt(r2);
      const double ov = rc - rr;
      const double s = rr > 0.0 ? ov / rr : 0.0;
      pfx[q] = s * dx;
      pfy[q] = s * dy;
      energy += 0.5 * ov * ov;
      max_ov = std::max(max_ov, ov);
    }
  }
  for (std::int32_t i = 0; i < b.n_mobile; ++i) {
    double sx = 0.0, sy = 0.0;
    for (std::int32_t q = list.in_start[i]; q < list.in_start[i + 1]; ++q) {
      sx -= pfx[list.in_pair[q]];
      sy -= pfy[list.in_pair[q]];
    }
    for (std::int32_t q = list.row_start[i]; q < list.row_start[i + 1]; ++q) {
      sx += pfx[q];
      sy += pfy[q];
    }
    for (std::size_t k = 0; k < b.ix.size(); ++k) {
      const double dx = minimum_image(b.x[i] - b.ix[k], b.lx, b.half_lx), dy = b.y[i] - b.iy[k];
      const double rc = b.r[i] + b.ir[k];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= rc * rc) continue;
      const double rr = std::sqrt(r2);
      const double ov = rc - rr;
      const double s = rr > 0.0 ? ov / rr : 0.0;
      sx += s * dx;
      sy += s * dy;
      energy += 0.5 * ov * ov;
      max_ov = std::max(max_ov, ov);
    }
    fx[i] = sx;
    fy[i] = sy;
  }
  return max_ov;
}

}  // namespace

State make_state(const Scene& scene, const std::vector<DiskPlacement>& mobile) {
  validate_scene(scene);
  std::int64_t n_large = 0;
  for (const DiskPlacement& d : mobile) n_large += d.large ? 1 : 0;
  if (n_large != scene.n_large ||
      static_cast<std::int64_t>(mobile.size()) - n_large != scene.n_small)
    throw std::invalid_argument("dem: make_state got " + std::to_string(mobile.size() - n_large) +
                                " small and " + std::to_string(n_large) +
                                " large disks; the scene has " + std::to_string(scene.n_small) +
                                " and " + std::to_string(scene.n_large));
  State s;
  s.lx = scene.lx;
  s.ly = scene.ly;
  auto add = [&](double px, double py, double diameter, Species sp, Kind kd) {
    if (px >= 0.5 * scene.lx) px -= scene.lx;
    if (px < -0.5 * scene.lx) px += scene.lx;
    s.x.push_back(px);
    s.y.push_back(py);
    s.radius.push_back(0.5 * diameter);
    s.mass.push_back(disk_mass(scene, diameter));
    s.species.push_back(static_cast<std::int32_t>(sp));
    s.kind.push_back(static_cast<std::int32_t>(kd));
  };
  for (const DiskPlacement& d : mobile)
    add(d.x, d.y, d.large ? scene.large_diameter : scene.small_diameter,
        d.large ? Species::Large : Species::Small, Kind::Mobile);
  const std::int64_t n_wall = wall_count(scene), per_wall = n_wall / 2;
  for (std::int64_t k = 0; k < n_wall; ++k)
    add(-0.5 * scene.lx + (static_cast<double>(k % per_wall) + 0.5) * scene.small_diameter,
        k < per_wall ? -0.5 * scene.ly : 0.5 * scene.ly, scene.small_diameter, Species::Small,
        Kind::Wall);
  for (int k = 0; k < scene.n_intruders; ++k) {
    add(0.0, intruder_y(scene, k), scene.intruder_diameter, Species::Intruder, Kind::Intruder);
    s.mass.back() *= scene.intruder_density;
  }
  const std::size_t total = s.x.size();
  s.vx.assign(total, 0.0);
  s.vy.assign(total, 0.0);
  s.fx.assign(total, 0.0);
  s.fy.assign(total, 0.0);
  s.intruder_image.assign(scene.n_intruders, 0);
  s.forces_valid = false;
  return s;
}

PackResult pack(const Scene& scene, const PackParams& pp, std::uint64_t seed,
                const Progress& progress) {
  validate_scene(scene);
  if (!(pp.max_overlap > 0))
    throw std::invalid_argument("dem: pack max_overlap must be positive (d)");
  if (pp.max_iterations <= 0)
    throw std::invalid_argument("dem: pack max_iterations must be positive");
  const double phi = nominal_packing_fraction(scene);
  if (pp.target_phi > 0.0 && std::fabs(phi - pp.target_phi) > pp.phi_tolerance)
    throw std::invalid_argument("dem: the scene gives phi = " + num(phi) +
                                ", not the target phi = " + num(pp.target_phi) + " (tolerance " +
                                num(pp.phi_tolerance) + ")");
  if (phi >= kClosePacking)
    throw PackingError("dem: cannot pack phi = " + num(phi) +
                       ": at or above hexagonal close packing " + num(kClosePacking));

  Bed b;
  const std::int64_t n_mobile = scene.n_small + scene.n_large;
  const std::int64_t n_wall = wall_count(scene);
  b.n_mobile = static_cast<std::int32_t>(n_mobile);
  b.n = static_cast<std::int32_t>(n_mobile + n_wall);
  b.lx = scene.lx;
  b.half_lx = 0.5 * scene.lx;
  b.x.resize(b.n);
  b.y.resize(b.n);
  b.r.resize(b.n);
  b.fixed.assign(b.n, 0);
  const double rs = 0.5 * scene.small_diameter, rl = 0.5 * scene.large_diameter;
  for (int k = 0; k < scene.n_intruders; ++k) {
    b.ix.push_back(0.0);
    b.iy.push_back(intruder_y(scene, k));
    b.ir.push_back(0.5 * scene.intruder_diameter);
  }
  // Wall disks: spaced d along each wall line.
  const std::int64_t per_wall = n_wall / 2;
  for (std::int64_t k = 0; k < n_wall; ++k) {
    const std::int64_t i = n_mobile + k;
    b.x[i] = -b.half_lx + (static_cast<double>(k % per_wall) + 0.5) * scene.small_diameter;
    b.y[i] = k < per_wall ? -0.5 * scene.ly : 0.5 * scene.ly;
    b.r[i] = rs;
    b.fixed[i] = 1;
  }
  // Mobile disks: uniform centres in the band between the wall disks,
  // outside the intruders. Ids [0, n_small) small, then large.
  const double y_room = scene.walls ? 0.5 * scene.ly - rs : 0.5 * scene.ly;
  for (std::int64_t i = 0; i < n_mobile; ++i) {
    b.r[i] = i < scene.n_small ? rs : rl;
    const CounterRng rng(RngStream::Placement, seed, static_cast<std::uint64_t>(i));
    bool placed = false;
    for (int a = 0; a < pp.max_placement_attempts && !placed; ++a) {
      const double px = -b.half_lx + rng.uniform(2 * static_cast<std::uint64_t>(a)) * scene.lx;
      const double py = -y_room + rng.uniform(2 * static_cast<std::uint64_t>(a) + 1) * 2.0 * y_room;
      bool inside = false;
      for (std::size_t k = 0; k < b.ix.size(); ++k) {
        const double dx = minimum_image(px - b.ix[k], b.lx, b.half_lx), dy = py - b.iy[k];
        if (dx * dx + dy * dy < b.ir[k] * b.ir[k]) inside = true;
      }
      if (inside) continue;
      b.x[i] = px >= b.half_lx ? px - scene.lx : px;
      b.y[i] = py;
      placed = true;
    }
    if (!placed)
      throw PackingError("dem: could not place disk " + std::to_string(i) +
                         " outside the intruders");
  }

  // FIRE. A disk squeezed hard against a wall can be pushed through the
  // gap between two wall disks while the initial overlaps relax (seen once
  // in a 64000-disk box). The plain minimisation runs first, so every
  // packing it gets right stays bit-identical; only if a mobile disk ends
  // beyond a wall line is the minimisation repeated from the same placement
  // with confinement: a disk that crosses a wall line is mirrored back
  // across it and stopped.
  const std::vector<double> placed_x = b.x, placed_y = b.y;
  const double wall_line = 0.5 * scene.ly;
  auto escaped = [&]() {
    if (!scene.walls) return false;
    for (std::int32_t i = 0; i < b.n_mobile; ++i)
      if (std::fabs(b.y[i]) > wall_line) return true;
    return false;
  };
  const double skin = 0.3 * scene.small_diameter;
  CellGrid grid;
  const double rmax = std::max(rs, rl);
  grid.setup(scene.lx, -0.5 * scene.ly - rmax, 0.5 * scene.ly + rmax, 2.0 * rmax + skin);
  double max_ov = 0.0;
  std::int64_t it = 0;
  for (bool confine : {false, true}) {
    if (confine) {
      if (!escaped()) break;
      b.x = placed_x;
      b.y = placed_y;
    }
    it = 0;
    max_ov = 0.0;
    HalfList list;
    ListScratch scratch;
    std::vector<double> xref, yref, pfx, pfy;
    std::vector<double> fx(b.n_mobile, 0.0), fy(b.n_mobile, 0.0), vx(b.n_mobile, 0.0),
        vy(b.n_mobile, 0.0);
    auto rebuild = [&]() {
      grid.bin(b.x.data(), b.y.data(), b.n);
      build_half_list(grid,
                      DiskArrays{b.x.data(), b.y.data(), b.r.data(), b.fixed.data(), b.n, b.lx},
                      skin, list, scratch);
      xref = b.x;
      yref = b.y;
    };
    rebuild();
    double dt = pp.fire_dt_start, alpha = 0.1;
    int n_positive = 0;
    double energy = 0.0;
    const std::int64_t report_every = std::max<std::int64_t>(1, pp.max_iterations / 200);
    for (;; ++it) {
      max_ov = overlap_forces(b, list, pfx, pfy, fx, fy, energy);
      if (max_ov <= pp.max_overlap) break;
      double power = 0.0, vnorm2 = 0.0, fnorm2 = 0.0, fmax2 = 0.0;
      for (std::int32_t i = 0; i < b.n_mobile; ++i) {
        power += fx[i] * vx[i] + fy[i] * vy[i];
        vnorm2 += vx[i] * vx[i] + vy[i] * vy[i];
        const double f2 = fx[i] * fx[i] + fy[i] * fy[i];
        fnorm2 += f2;
        fmax2 = std::max(fmax2, f2);
      }
      if (std::sqrt(fmax2) < pp.jammed_force)
        throw PackingError("dem: packing is jammed at phi = " + num(phi) +
                           ": forces balanced (largest " + num(std::sqrt(fmax2)) +
                           " k_n d) with overlaps up to " + num(max_ov) + " d > " +
                           num(pp.max_overlap) + " d left after " + std::to_string(it) +
                           " FIRE iterations; the target is above jamming");
      if (it >= pp.max_iterations)
        throw PackingError("dem: packing did not converge in " + std::to_string(pp.max_iterations) +
                           " FIRE iterations at phi = " + num(phi) + ": largest overlap " +
                           num(max_ov) + " d > " + num(pp.max_overlap) +
                           " d (is the target above jamming?)");
      if (power > 0.0) {
        const double mix = fnorm2 > 0.0 ? alpha * std::sqrt(vnorm2 / fnorm2) : 0.0;
        for (std::int32_t i = 0; i < b.n_mobile; ++i) {
          vx[i] = (1.0 - alpha) * vx[i] + mix * fx[i];
          vy[i] = (1.0 - alpha) * vy[i] + mix * fy[i];
        }
        if (++n_positive > 5) {
          dt = std::min(dt * 1.1, pp.fire_dt_max);
          alpha *= 0.99;
        }
      } else {
        std::fill(vx.begin(), vx.end(), 0.0);
        std::fill(vy.begin(), vy.end(), 0.0);
        dt *= 0.5;
        alpha = 0.1;
        n_positive = 0;
      }
      double maxd2 = 0.0;
      for (std::int32_t i = 0; i < b.n_mobile; ++i) {
        vx[i] += dt * fx[i];
        vy[i] += dt * fy[i];
        double xn = b.x[i] + dt * vx[i];
        if (xn >= b.half_lx)
          xn -= b.lx;
        else if (xn < -b.half_lx)
          xn += b.lx;
        b.x[i] = xn;
        b.y[i] += dt * vy[i];
        if (confine && std::fabs(b.y[i]) > wall_line) {
          b.y[i] = std::copysign(2.0 * wall_line - std::fabs(b.y[i]), b.y[i]);
          vx[i] = vy[i] = 0.0;
        }
        const double ddx = minimum_image(xn - xref[i], b.lx, b.half_lx), ddy = b.y[i] - yref[i];
        maxd2 = std::max(maxd2, ddx * ddx + ddy * ddy);
      }
      if (2.0 * std::sqrt(maxd2) > skin) rebuild();
      if (progress && it % report_every == 0) progress(it, pp.max_iterations);
    }
    if (progress) progress(it, pp.max_iterations);
  }
  if (escaped())
    throw PackingError(
        "dem: a mobile disk ended beyond a wall line after the confined minimisation");

  // Renumber the mobile disks along cell rows (stable in the old id).
  std::vector<std::int32_t> order(b.n_mobile);
  std::iota(order.begin(), order.end(), 0);
  std::vector<std::int64_t> key(b.n_mobile);
  for (std::int32_t i = 0; i < b.n_mobile; ++i)
    key[i] = static_cast<std::int64_t>(grid.cell_y(b.y[i])) * grid.nx() + grid.cell_x(b.x[i]);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::int32_t a, std::int32_t c) { return key[a] < key[c]; });

  std::vector<DiskPlacement> mobile(b.n_mobile);
  for (std::int32_t k = 0; k < b.n_mobile; ++k) {
    const std::int32_t i = order[k];
    mobile[k] = {b.x[i], b.y[i], i >= scene.n_small};
  }
  PackResult res;
  res.state = make_state(scene, mobile);
  res.phi = phi;
  res.max_overlap = max_ov;
  res.iterations = it;
  return res;
}

}  // namespace granudrag::dem
