// What the bed does around dragged intruders, read from one snapshot (the
// final state of a drag run): the structure of the gap between two
// intruders, and the mass the pair carries along.
//
// Gap. The gap of a pair is the channel between the two discs: the points
// whose projection s on the axis from the lower centre c_l to the upper
// centre c_u lies in (0, |c_u - c_l|), whose distance t from that axis is
// below the mean intruder radius R, and that lie outside both intruders. It
// is the region whose contents push the two apart (for Delta - D = 0.5 d it
// is a waist 0.5 d wide at t = 0 that no disk fits into). Its packing
// fraction is the area of disks inside it over its area, both counted on a
// square sample grid of spacing `grid_step` (disk overlaps count once, disks
// cut by the boundary count by their inside part); the error of the count
// is ~ perimeter * step / area, below 1% for the default 0.02 d.
//
// Faces. The contact forces on each intruder (the `contacts` stage's
// network: normal and tangential, paper Eqs. (2)-(3)) are split by where
// the other body sits: on the inner face, the half toward the partner
// (y_j - y_i has the sign of y_partner - y_i), or on the outer face. With
// a = the force's y component toward the partner (the lift convention of
// the steady stage: lower +F_y, upper -F_y, positive = attraction),
// inner_push = -sum_inner a (what pushes the pair apart) and outer_push =
// sum_outer a (what pushes it together), so lift = outer_push - inner_push
// is exactly the intruder's contact force as a lift. A contact between the
// two intruders counts as inner.
//
// Bridge. The gap is bridged when a path of contacts joins the two
// intruders through disks whose centres lie in the gap region (or directly):
// a force chain across the gap, the clog that earlier studies invoke for
// the repulsion at narrow gaps. Found by union-find over those contacts.
//
// Strip. The bed's momentum along the drag divided by the intruders' speed
// is the mass that, moving with the intruders, would carry it:
// M_carried = sum_j m_j vx_j / V over mobile disks. Divided by the bed's
// mass per unit area rho and the box width Lx it is the width of an
// equivalent strip that spans the periodic box: w = M_carried / (rho Lx).
// The yield force gives a second such width from the mass it holds,
// w_Y = F_Y / (mu_b g rho Lx) (paper Eq. (F_Y = mu_b M_Y g)).
//
// Units: lengths d, masses m (the small disk), forces k_n d, speeds
// d/sqrt(m/k_n).
#pragma once

#include <cstdint>
#include <span>
#include <string>

namespace granudrag::analysis {

// One snapshot of the bed (every particle: mobile, wall and intruder),
// periodic along x with width lx; kind: 0 mobile, 1 wall, 2 intruder.
struct BedSnapshot {
  std::span<const double> x, y, vx, radius, mass;
  std::span<const std::int64_t> kind;
  double lx = 0.0;  // d
  double ly = 0.0;  // d
};

// Contacts as the `contacts` stage stores them: the force (fx, fy) on body
// i from body j (on j: the negative), k_n d.
struct ContactList {
  std::span<const std::int64_t> i, j;
  std::span<const double> fx, fy;
};

struct GapStructure {
  double gap = 0.0;               // |c_u - c_l| - R_u - R_l, d
  double area = 0.0;              // area of the gap region, d^2
  double packing_fraction = 0.0;  // disk area / area inside the region
  int disks = 0;                  // disks whose centre lies in the region
  bool bridged = false;           // a contact path across the gap joins the intruders
  // Per intruder, [0] the lower and [1] the upper one (k_n d):
  double inner_push[2] = {0.0, 0.0};  // contacts on the face toward the partner
  double outer_push[2] = {0.0, 0.0};  // contacts on the far face
  int inner_contacts[2] = {0, 0};
  int outer_contacts[2] = {0, 0};
  double lift(int i) const { return outer_push[i] - inner_push[i]; }
};

// The gap of the two intruders of `bed` (kind 2; exactly two are required,
// std::invalid_argument otherwise) and the faces of their contacts.
GapStructure gap_structure(const BedSnapshot& bed, const ContactList& contacts,
                           double grid_step = 0.02);

struct CarriedMass {
  double V = 0.0;            // mean x speed of the intruders
  double momentum = 0.0;     // sum of m vx over mobile disks, m d/sqrt(m/k_n)
  double mass = 0.0;         // momentum / V, m (NaN when V = 0)
  double bed_density = 0.0;  // mobile mass / (lx ly - intruder area), m/d^2
  double strip_width = 0.0;  // mass / (bed_density lx), d
};
CarriedMass carried_mass(const BedSnapshot& bed);

// The bed's mean mass per unit area: mobile mass over the box area left by
// the intruders (m/d^2); of a snapshot, as carried_mass computes it.
double bed_density(double mobile_mass, double lx, double ly, double intruder_area);
double bed_density(const BedSnapshot& bed);

// The width of a strip spanning the periodic box of width lx whose bed mass
// is `mass` (d): mass / (density lx).
double strip_width(double mass, double density, double lx);

}  // namespace granudrag::analysis
