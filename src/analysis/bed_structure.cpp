#include "analysis/bed_structure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace granudrag::analysis {

namespace {

constexpr std::int64_t kMobile = 0, kIntruder = 2;

double wrap(double dx, double lx) {
  return lx > 0.0 ? dx - lx * std::round(dx / lx) : dx;
}

void check_sizes(const BedSnapshot& bed) {
  const std::size_t n = bed.x.size();
  if (bed.y.size() != n || bed.radius.size() != n || bed.kind.size() != n ||
      (!bed.vx.empty() && bed.vx.size() != n) || (!bed.mass.empty() && bed.mass.size() != n))
    throw std::invalid_argument("bed snapshot: the particle arrays differ in length");
}

}  // namespace

GapStructure gap_structure(const BedSnapshot& bed, const ContactList& contacts, double grid_step) {
  check_sizes(bed);
  if (!(grid_step > 0.0)) throw std::invalid_argument("gap_structure: grid_step must be > 0");
  std::vector<std::size_t> intruders;
  for (std::size_t i = 0; i < bed.kind.size(); ++i)
    if (bed.kind[i] == kIntruder) intruders.push_back(i);
  if (intruders.size() != 2)
    throw std::invalid_argument("gap_structure: needs exactly two intruders, the snapshot has " +
                                std::to_string(intruders.size()));
  // Lower first.
  if (bed.y[intruders[0]] > bed.y[intruders[1]]) std::swap(intruders[0], intruders[1]);
  const std::size_t il = intruders[0], iu = intruders[1];
  const double ax = wrap(bed.x[iu] - bed.x[il], bed.lx), ay = bed.y[iu] - bed.y[il];
  const double dist = std::hypot(ax, ay);
  if (!(dist > 0.0)) throw std::invalid_argument("gap_structure: the intruders coincide");
  const double ex = ax / dist, ey = ay / dist;  // axis, lower -> upper
  const double R = 0.5 * (bed.radius[il] + bed.radius[iu]);

  GapStructure out;
  out.gap = dist - bed.radius[il] - bed.radius[iu];

  // Region coordinates of a point p: s along the axis from c_l, t across it.
  auto coords = [&](double px, double py) {
    const double dx = wrap(px - bed.x[il], bed.lx), dy = py - bed.y[il];
    return std::pair{dx * ex + dy * ey, -dx * ey + dy * ex};
  };
  auto outside_intruders = [&](double s, double t) {
    const double rl = bed.radius[il], ru = bed.radius[iu];
    return s * s + t * t >= rl * rl && (s - dist) * (s - dist) + t * t >= ru * ru;
  };

  // Sample grid over s in (0, dist), t in (-R, R), cell centres.
  const auto ns = static_cast<std::size_t>(std::ceil(dist / grid_step));
  const auto nt = static_cast<std::size_t>(std::ceil(2.0 * R / grid_step));
  const double hs = dist / double(ns), ht = 2.0 * R / double(nt);
  std::vector<char> region(ns * nt, 0), covered(ns * nt, 0);
  std::size_t region_cells = 0;
  for (std::size_t a = 0; a < ns; ++a)
    for (std::size_t b = 0; b < nt; ++b) {
      const double s = (double(a) + 0.5) * hs, t = -R + (double(b) + 0.5) * ht;
      if (outside_intruders(s, t)) {
        region[a * nt + b] = 1;
        ++region_cells;
      }
    }

  std::vector<char> in_gap(bed.x.size(), 0);
  in_gap[il] = in_gap[iu] = 1;
  for (std::size_t j = 0; j < bed.x.size(); ++j) {
    if (bed.kind[j] == kIntruder) continue;
    const double r = bed.radius[j];
    const auto [s, t] = coords(bed.x[j], bed.y[j]);
    if (s > 0.0 && s < dist && std::abs(t) < R && outside_intruders(s, t)) {
      ++out.disks;
      in_gap[j] = 1;
    }
    // The disk's cells (its bounding box in the rotated frame).
    if (s + r < 0.0 || s - r > dist || t + r < -R || t - r > R) continue;
    const auto a0 = static_cast<long>(std::floor((s - r) / hs));
    const auto a1 = static_cast<long>(std::floor((s + r) / hs));
    const auto b0 = static_cast<long>(std::floor((t - r + R) / ht));
    const auto b1 = static_cast<long>(std::floor((t + r + R) / ht));
    for (long a = std::max(a0, 0L); a <= std::min(a1, long(ns) - 1); ++a)
      for (long b = std::max(b0, 0L); b <= std::min(b1, long(nt) - 1); ++b) {
        const double cs = (double(a) + 0.5) * hs - s, ct = -R + (double(b) + 0.5) * ht - t;
        if (cs * cs + ct * ct < r * r) covered[std::size_t(a) * nt + std::size_t(b)] = 1;
      }
  }
  std::size_t material = 0;
  for (std::size_t k = 0; k < region.size(); ++k) material += region[k] && covered[k];
  out.area = double(region_cells) * hs * ht;
  out.packing_fraction = region_cells ? double(material) / double(region_cells) : 0.0;

  // Faces: each contact on an intruder, by the side of the other body.
  if (contacts.j.size() != contacts.i.size() || contacts.fx.size() != contacts.i.size() ||
      contacts.fy.size() != contacts.i.size())
    throw std::invalid_argument("gap_structure: the contact arrays differ in length");
  for (std::size_t c = 0; c < contacts.i.size(); ++c)
    for (const std::int64_t id : {contacts.i[c], contacts.j[c]})
      if (id < 0 || std::size_t(id) >= bed.x.size())
        throw std::invalid_argument("gap_structure: a contact names particle " +
                                    std::to_string(id) + " of " + std::to_string(bed.x.size()));
  const std::size_t self[2] = {il, iu};
  // Bridge: union-find over the contacts between gap disks and intruders.
  std::vector<std::size_t> parent(bed.x.size());
  for (std::size_t k = 0; k < parent.size(); ++k) parent[k] = k;
  auto root = [&](std::size_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (std::size_t c = 0; c < contacts.i.size(); ++c) {
    const auto a = static_cast<std::size_t>(contacts.i[c]),
               b = static_cast<std::size_t>(contacts.j[c]);
    if (!in_gap[a] || !in_gap[b]) continue;
    parent[root(a)] = root(b);
  }
  out.bridged = root(il) == root(iu);
  for (std::size_t c = 0; c < contacts.i.size(); ++c)
    for (int side = 0; side < 2; ++side) {
      const auto i = static_cast<std::int64_t>(self[side]);
      if (contacts.i[c] != i && contacts.j[c] != i) continue;
      const bool first = contacts.i[c] == i;
      const auto other = static_cast<std::size_t>(first ? contacts.j[c] : contacts.i[c]);
      const double toward = side == 0 ? 1.0 : -1.0;  // +y for the lower, -y for the upper
      const double a = toward * (first ? contacts.fy[c] : -contacts.fy[c]);
      const bool inner =
          bed.kind[other] == kIntruder || toward * (bed.y[other] - bed.y[self[side]]) > 0.0;
      if (inner) {
        out.inner_push[side] -= a;
        ++out.inner_contacts[side];
      } else {
        out.outer_push[side] += a;
        ++out.outer_contacts[side];
      }
    }
  return out;
}

double bed_density(const BedSnapshot& bed) {
  check_sizes(bed);
  double mobile = 0.0, intruder_area = 0.0;
  for (std::size_t j = 0; j < bed.x.size(); ++j) {
    if (bed.kind[j] == kMobile) mobile += bed.mass[j];
    if (bed.kind[j] == kIntruder) intruder_area += std::numbers::pi * bed.radius[j] * bed.radius[j];
  }
  return bed_density(mobile, bed.lx, bed.ly, intruder_area);
}

double bed_density(double mobile_mass, double lx, double ly, double intruder_area) {
  const double area = lx * ly - intruder_area;
  return area > 0.0 ? mobile_mass / area : std::nan("");
}

double strip_width(double mass, double density, double lx) {
  return mass / (density * lx);
}

CarriedMass carried_mass(const BedSnapshot& bed) {
  check_sizes(bed);
  if (bed.vx.empty() || bed.mass.empty())
    throw std::invalid_argument("carried_mass: the snapshot needs vx and mass");
  CarriedMass out;
  int n_intruder = 0;
  for (std::size_t j = 0; j < bed.x.size(); ++j) {
    if (bed.kind[j] == kMobile) out.momentum += bed.mass[j] * bed.vx[j];
    if (bed.kind[j] == kIntruder) {
      out.V += bed.vx[j];
      ++n_intruder;
    }
  }
  if (n_intruder == 0) throw std::invalid_argument("carried_mass: the snapshot has no intruder");
  out.V /= double(n_intruder);
  out.mass = out.V != 0.0 ? out.momentum / out.V : std::nan("");
  out.bed_density = bed_density(bed);
  out.strip_width = strip_width(out.mass, out.bed_density, bed.lx);
  return out;
}

}  // namespace granudrag::analysis
