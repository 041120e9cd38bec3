// Two-lane arithmetic (dem/lanes.h): every lane must give the bits of the
// scalar code, or the portable build's results would differ from the
// x86-64-v3 build's. Checked on the helpers at their edge cases (signed
// zeros, infinities, NaN) and on the contact law over contacts that stick,
// slide, separate and pull.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "dem/contact_laws.h"
#include "dem/lanes.h"
#include "dem/neighbor.h"

namespace granudrag::dem {
namespace {

std::uint64_t bits(double v) {
  return std::bit_cast<std::uint64_t>(v);
}

const std::vector<double>& edge_values() {
  static const std::vector<double> v = {0.0,
                                        -0.0,
                                        1.0,
                                        -2.5,
                                        1e-300,
                                        -7e-310,
                                        3.0e200,
                                        std::numeric_limits<double>::infinity(),
                                        -std::numeric_limits<double>::infinity(),
                                        0.1,
                                        -0.3};
  return v;
}

TEST(Lanes, HelpersGiveTheScalarBitsInEveryLane) {
  for (double a : edge_values()) {
    for (double b : edge_values()) {
      const Lane2 va = {a, b}, vb = {b, a};
      const Lane2 s = lane_sqrt(va);
      if (a >= 0) {
        EXPECT_EQ(bits(s[0]), bits(std::sqrt(a))) << a;
      }
      if (b >= 0) {
        EXPECT_EQ(bits(s[1]), bits(std::sqrt(b))) << b;
      }
      const Lane2 f = lane_fabs(va);
      EXPECT_EQ(bits(f[0]), bits(std::fabs(a)));
      EXPECT_EQ(bits(f[1]), bits(std::fabs(b)));
      const Lane2 c = lane_copysign(va, vb);
      EXPECT_EQ(bits(c[0]), bits(std::copysign(a, b))) << a << " " << b;
      EXPECT_EQ(bits(c[1]), bits(std::copysign(b, a))) << b << " " << a;
      const Mask2 lt = va < vb;
      const Lane2 sel = select(lt, va, vb);
      EXPECT_EQ(bits(sel[0]), bits(select(a < b, a, b)));
      EXPECT_EQ(bits(sel[1]), bits(select(b < a, b, a)));
      EXPECT_EQ(any_lane(lt), (a < b) || (b < a));
      const Mask2 nf = lane_not_finite(va);
      EXPECT_EQ(nf[0] != 0, !std::isfinite(a)) << a;
      EXPECT_EQ(nf[1] != 0, !std::isfinite(b)) << b;
      if (!std::signbit(a) && !std::signbit(b)) {
        // The running maximum of numbers >= +0 (a squared distance, never
        // -0): the larger bits.
        const Lane2 mx = lane_max_of_numbers(va, vb);
        EXPECT_EQ(bits(mx[0]), std::max(bits(a), bits(b))) << a << " " << b;
        EXPECT_EQ(bits(mx[1]), std::max(bits(a), bits(b))) << a << " " << b;
      }
      const Lane2 m = minimum_image(va, 10.0, 5.0);
      EXPECT_EQ(bits(m[0]), bits(minimum_image(a, 10.0, 5.0)));
      EXPECT_EQ(bits(m[1]), bits(minimum_image(b, 10.0, 5.0)));
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Lane2 n = lane_fabs(Lane2{-nan, 1.0});
  EXPECT_TRUE(std::isnan(n[0]));
  EXPECT_FALSE(std::signbit(n[0]));
  // A NaN never enters the running maximum, and is not finite.
  const Lane2 kept = lane_max_of_numbers(Lane2{nan, 2.0}, Lane2{3.0, 1.0});
  EXPECT_EQ(kept[0], 3.0);
  EXPECT_EQ(kept[1], 2.0);
  EXPECT_NE(lane_not_finite(Lane2{nan, 1.0})[0], 0);
  EXPECT_EQ(lane_not_finite(Lane2{nan, 1.0})[1], 0);
}

// A law on two contacts at once against one at a time, over a grid of
// overlaps, velocities, spring states and displacements that covers the
// sticking and the sliding branch, F_n < 0, and both signs of the spring.
template <class Law>
void expect_two_lanes_equal_the_scalar_law() {
  ContactParams p;
  p.kn = 1.0;
  p.kt = 0.7;
  p.eta_n = 0.9;
  p.eta_t = 0.4;
  p.mu = 0.25;
  const Law law = Law::from(p);
  const double overlaps[] = {1e-4, 0.01, 0.05};
  const double vns[] = {-0.2, 0.0, 0.03, 0.5};
  const double vts[] = {-0.1, 0.0, 0.02};
  const double xis[] = {-0.03, 0.0, 0.001, 0.05};
  int sliding = 0, sticking = 0, pulling = 0;
  for (double ov : overlaps)
    for (double vn : vns)
      for (double vt : vts)
        for (double xi : xis) {
          const BasicContactKinematics<double> a{ov, vn, vt, 1e-3, 0.25};
          const BasicContactKinematics<double> b{0.5 * ov, -vn, 0.5 * vt, -2e-3, 0.47};
          double xa = xi, xb = -0.5 * xi;
          const ContactForce fa = law.evaluate(a, xa);
          const ContactForce fb = law.evaluate(b, xb);
          const BasicContactKinematics<Lane2> two{Lane2{a.overlap, b.overlap}, Lane2{a.vn, b.vn},
                                                  Lane2{a.vt, b.vt}, Lane2{a.dxi, b.dxi},
                                                  Lane2{a.r_eff, b.r_eff}};
          Lane2 x2 = {xi, -0.5 * xi};
          const BasicContactForce<Lane2> f2 = law.evaluate(two, x2);
          EXPECT_EQ(bits(f2.fn[0]), bits(fa.fn));
          EXPECT_EQ(bits(f2.ft[0]), bits(fa.ft));
          EXPECT_EQ(bits(x2[0]), bits(xa));
          EXPECT_EQ(f2.sliding[0] != 0, fa.sliding);
          EXPECT_EQ(bits(f2.fn[1]), bits(fb.fn));
          EXPECT_EQ(bits(f2.ft[1]), bits(fb.ft));
          EXPECT_EQ(bits(x2[1]), bits(xb));
          EXPECT_EQ(f2.sliding[1] != 0, fb.sliding);
          sliding += fa.sliding + fb.sliding;
          sticking += !fa.sliding + !fb.sliding;
          pulling += (fa.fn < 0) + (fb.fn < 0);
        }
  // The grid reaches every branch.
  EXPECT_GT(sliding, 10);
  EXPECT_GT(sticking, 10);
  EXPECT_GT(pulling, 5);
}

TEST(Lanes, ContactLawOnTwoLanesEqualsTheScalarLaw) {
  expect_two_lanes_equal_the_scalar_law<LinearSpringDashpot>();
}

TEST(Lanes, HertzMindlinLawOnTwoLanesEqualsTheScalarLaw) {
  expect_two_lanes_equal_the_scalar_law<HertzMindlinTsuji>();
}

}  // namespace
}  // namespace granudrag::dem
