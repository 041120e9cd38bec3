// The gap structure and the carried mass of analysis/bed_structure.h on
// hand-built snapshots whose numbers are worked out below.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/bed_structure.h"

namespace granudrag::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

struct Scene {
  std::vector<double> x, y, vx, r, m;
  std::vector<std::int64_t> kind;
  double lx = 100.0, ly = 60.0;
  void add(double px, double py, double radius, std::int64_t k, double v = 0.0) {
    x.push_back(px);
    y.push_back(py);
    r.push_back(radius);
    kind.push_back(k);
    vx.push_back(v);
    m.push_back(radius * radius * 4.0);  // the small disk (r = 0.5) has m = 1
  }
  BedSnapshot view() const { return {x, y, vx, r, m, kind, lx, ly}; }
};

// Two intruders of radius 5 with centres 11 d apart (gap 1 d) and one disk
// of radius 0.5 touching both at the middle. The region is the rectangle
// s in (0, 11), |t| < 5 minus the two half discs inside it: 110 - 25 pi =
// 31.460 d^2; the disk lies wholly inside: phi = (pi/4) / 31.460 = 0.02497.
TEST(BedStructure, GapAreaAndPackingFractionOfOneDisk) {
  Scene s;
  s.add(3.0, -5.5, 5.0, 2);
  s.add(3.0, 5.5, 5.0, 2);
  s.add(3.0, 0.0, 0.5, 0);
  s.add(30.0, 0.0, 0.5, 0);  // far away: not in the gap
  const GapStructure g = gap_structure(s.view(), {});
  EXPECT_NEAR(g.gap, 1.0, 1e-12);
  const double area = 110.0 - 25.0 * kPi;
  EXPECT_NEAR(g.area, area, 0.01 * area);
  EXPECT_NEAR(g.packing_fraction, 0.25 * kPi / area, 0.01 * 0.25 * kPi / area);
  EXPECT_EQ(g.disks, 1);
  EXPECT_EQ(g.inner_contacts[0] + g.inner_contacts[1], 0);
  EXPECT_FALSE(g.bridged);
}

// A disk in a 0.8 d gap pushes both intruders apart by 0.2 k_n d; a disk on
// top of the upper intruder pushes it down (toward the lower one) by 0.1;
// a disk beside it (contact normal along x) pushes only along x. So the
// upper intruder has inner push 0.2, outer push 0.1 and lift 0.1 - 0.2 =
// -0.1 (repulsive), the lower one inner 0.2 and lift -0.2. The lower
// contact is listed from the disk's side (the force on the intruder is its
// negative). The pair straddles the periodic edge x = +-lx/2: the disk
// count must use the minimum image.
TEST(BedStructure, InnerAndOuterPushesAcrossThePeriodicEdge) {
  Scene s;
  const double x0 = 49.9;  // near +lx/2 = 50
  s.add(x0, -5.4, 5.0, 2);
  s.add(x0, 5.4, 5.0, 2);
  s.add(x0 - 100.0, 0.0, 0.5, 0);               // 2: the gap disk, one image away
  s.add(x0, 5.4 + 5.5 - 0.05, 0.5, 0);          // 3: on top of the upper intruder
  s.add(x0 + 5.5 - 0.02 - 100.0, 5.4, 0.5, 0);  // 4: beside it, across the edge
  const std::vector<std::int64_t> ci = {2, 1, 1, 1}, cj = {0, 2, 3, 4};
  const std::vector<double> fx = {0.0, 0.0, 0.0, -0.04}, fy = {0.2, 0.2, -0.1, 0.0};
  const GapStructure g = gap_structure(s.view(), {ci, cj, fx, fy});
  EXPECT_NEAR(g.inner_push[0], 0.2, 1e-15);
  EXPECT_NEAR(g.inner_push[1], 0.2, 1e-15);
  EXPECT_NEAR(g.outer_push[1], 0.1, 1e-15);
  EXPECT_NEAR(g.outer_push[0], 0.0, 0.0);
  EXPECT_EQ(g.inner_contacts[0], 1);
  EXPECT_EQ(g.inner_contacts[1], 1);
  EXPECT_EQ(g.outer_contacts[1], 2);
  EXPECT_NEAR(g.lift(1), -0.1, 1e-15);
  EXPECT_NEAR(g.lift(0), -0.2, 1e-15);
  EXPECT_EQ(g.disks, 1);
  EXPECT_GT(g.packing_fraction, 0.0);
  EXPECT_TRUE(g.bridged);  // the gap disk touches both
}

// Two disks stacked in a 2 d gap: lower - d1 - d2 is not a bridge until d2
// touches the upper intruder; a chain through a disk outside the gap (beside
// the pair) does not count.
TEST(BedStructure, ABridgeIsAContactPathAcrossTheGap) {
  Scene s;
  s.add(0.0, -6.0, 5.0, 2);
  s.add(0.0, 6.0, 5.0, 2);
  s.add(0.0, -0.5, 0.5, 0);  // 2: on the lower intruder
  s.add(0.0, 0.5, 0.5, 0);   // 3: on the upper one
  s.add(8.0, 0.0, 0.5, 0);   // 4: beside the pair, outside the gap region
  const std::vector<double> zero(3, 0.0);
  {
    const std::vector<std::int64_t> ci = {0, 2, 3}, cj = {2, 3, 4};
    EXPECT_FALSE(gap_structure(s.view(), {ci, cj, zero, zero}).bridged);
  }
  {
    const std::vector<std::int64_t> ci = {0, 1, 4}, cj = {4, 4, 2};  // around the outside
    EXPECT_FALSE(gap_structure(s.view(), {ci, cj, zero, zero}).bridged);
  }
  {
    const std::vector<std::int64_t> ci = {0, 2, 1}, cj = {2, 3, 3};
    EXPECT_TRUE(gap_structure(s.view(), {ci, cj, zero, zero}).bridged);
  }
}

// Intruders in contact with each other (an independent pair closing up):
// their mutual push is an inner one on both.
TEST(BedStructure, ContactBetweenTheIntrudersIsInner) {
  Scene s;
  s.add(0.0, -4.95, 5.0, 2);
  s.add(0.0, 4.95, 5.0, 2);
  const std::vector<std::int64_t> ci = {0}, cj = {1};
  const std::vector<double> fx = {0.0}, fy = {-0.1};
  const GapStructure g = gap_structure(s.view(), {ci, cj, fx, fy});
  EXPECT_NEAR(g.gap, -0.1, 1e-12);
  EXPECT_NEAR(g.inner_push[0], 0.1, 1e-15);
  EXPECT_NEAR(g.inner_push[1], 0.1, 1e-15);
  EXPECT_EQ(g.packing_fraction, 0.0);
  EXPECT_TRUE(g.bridged);  // directly
}

TEST(BedStructure, NeedsExactlyTwoIntruders) {
  Scene s;
  s.add(0.0, 0.0, 5.0, 2);
  s.add(20.0, 0.0, 0.5, 0);
  EXPECT_THROW(gap_structure(s.view(), {}), std::invalid_argument);
  // A contact naming a particle the snapshot does not have.
  s.add(0.0, 20.0, 5.0, 2);
  const std::vector<std::int64_t> ci = {0}, cj = {7};
  const std::vector<double> f = {0.0};
  EXPECT_THROW(gap_structure(s.view(), {ci, cj, f, f}), std::invalid_argument);
}

// Mobile disks of mass 1 (r = 0.5) and 1.96 (r = 0.7): momentum 1 * 0.5 +
// 1.96 * 0.25 = 0.99; intruders at V = 0.1 -> carried mass 9.9 m. Wall
// disks (kind 1) carry nothing. Density: mobile mass 2.96 over 100 * 60 -
// 2 * 25 pi; strip width = 9.9 / (rho 100).
TEST(BedStructure, CarriedMassIsTheBedMomentumOverV) {
  Scene s;
  s.add(0.0, -10.0, 5.0, 2, 0.1);
  s.add(0.0, 10.0, 5.0, 2, 0.1);
  s.add(20.0, 0.0, 0.5, 0, 0.5);
  s.add(25.0, 0.0, 0.7, 0, 0.25);
  s.add(0.0, -29.5, 0.5, 1, 3.0);
  const CarriedMass c = carried_mass(s.view());
  EXPECT_NEAR(c.V, 0.1, 1e-15);
  EXPECT_NEAR(c.momentum, 0.99, 1e-12);
  EXPECT_NEAR(c.mass, 9.9, 1e-10);
  const double rho = 2.96 / (6000.0 - 50.0 * kPi);
  EXPECT_NEAR(c.bed_density, rho, 1e-12);
  EXPECT_NEAR(c.strip_width, 9.9 / (rho * 100.0), 1e-9);
}

}  // namespace
}  // namespace granudrag::analysis
