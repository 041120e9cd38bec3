// The engine's private parts (simulation.cpp and its role files include
// this header; nothing else does): the per-thread slots, the kick and drift
// loops over restrict-qualified arrays, and Simulation::Impl, the engine's
// state and the declarations of its phases. Each phase is defined in the
// file of its role:
//   simulation.cpp             constructor, the step loop (phases A-E of the
//                              design essay there), watchdog, public API
//   simulation_lists.cpp       contact lists: candidates, near and far pairs,
//                              springs carried across draws, the contact skin
//   simulation_shares.cpp      the threads' shares of rows and disks
//   simulation_pairs.cpp       the pair kernel and the far-pair test (phase C)
//   simulation_kicks.cpp       kick + drift (phase A), gather + kick (phase E)
//   simulation_intruders.cpp   intruder lists, contacts and motion (phase D)
// Splitting by role moved code only: no floating-point operation changed
// order (the golden-hash tests hold the bits).
#pragma once

#include <omp.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <type_traits>
#include <utility>

#include "dem/barrier.h"
#include "dem/contact_laws.h"
#include "dem/neighbor.h"
#include "dem/simulation.h"

namespace granudrag::dem {

namespace sim_detail {

// Whether the compiler vectorises the hot loops (x86-64-v3). There every
// element computes both outcomes and a mask selects one. The portable build
// runs the bulk of each loop on Lane2 (two elements per SSE2 instruction,
// both outcomes selected in the same way) and the remainder, one element,
// with a branch that skips the discarded work (the square root and division
// of an open pair or a stuck disk). All give the same values; the
// golden-hash tests run in both builds.
#if defined(__AVX2__)
constexpr bool kVectorisedLoops = true;
#else
constexpr bool kVectorisedLoops = false;
#endif

// Implicit Coulomb friction with velocity budget `budget` = mu_b g h: the
// disk stops exactly when |v| <= budget, else |v| loses budget. Both
// outcomes are computed and selected (a resting disk's discarded scale may
// be NaN, 0/0 at v = 0 and mu_b = 0), so the kick loops have no branch
// from disk to disk. On a group of lanes (Lane2, Lane4) one branch skips the
// square root and division when every disk of the group stays stuck: the
// selects would give zeros there. A bed at rest is stuck nearly everywhere
// (docs/log/2026-12-22-design-measurements.md), and its disks, in cell
// order, stick in runs, which the predictor follows.
template <class V>
[[gnu::always_inline]] inline void bottom_friction_stick(V& vx, V& vy, double budget) {
  const V s2 = vx * vx + vy * vy;
  const auto stuck = s2 <= budget * budget;
  if constexpr (!kVectorisedLoops && std::is_same_v<V, double>) {
    if (stuck) {  // scalar code: skip the square root and division
      vx = 0.0;
      vy = 0.0;
      return;
    }
  }
  if constexpr (!std::is_same_v<V, double>) {
    if (all_lanes(stuck)) {
      vx = V{};
      vy = V{};
      return;
    }
  }
  const V scale = 1.0 - budget / lane_sqrt(s2);
  vx = select(stuck, V{}, vx * scale);
  vy = select(stuck, V{}, vy * scale);
}

// One half kick of length h with acceleration (ax, ay) from every force but
// the bottom friction, then the bottom friction. The law is a template
// argument so each kick loop is compiled once per law, without a switch.
template <BottomFriction kLaw, class V>
[[gnu::always_inline]] inline void half_kick(V& vx, V& vy, V ax, V ay, double h, double mu_g) {
  if constexpr (kLaw == BottomFriction::Implicit) {
    vx += h * ax;
    vy += h * ay;
    bottom_friction_stick(vx, vy, mu_g * h);
  } else if constexpr (kLaw == BottomFriction::NaiveSign) {
    const V s = lane_sqrt(vx * vx + vy * vy);
    const auto moving = s > 0.0;
    ax = select(moving, ax - mu_g * vx / s, ax);
    ay = select(moving, ay - mu_g * vy / s, ay);
    vx += h * ax;
    vy += h * ay;
  } else {
    vx += h * ax;
    vy += h * ay;
  }
}

// Calls f with the bottom-friction law and the presence of external forces
// as compile-time constants.
template <class F>
void dispatch_kick(BottomFriction law, bool external, F&& f) {
  auto with_law = [&](auto ext) {
    switch (law) {
      case BottomFriction::Implicit:
        return f(std::integral_constant<BottomFriction, BottomFriction::Implicit>{}, ext);
      case BottomFriction::NaiveSign:
        return f(std::integral_constant<BottomFriction, BottomFriction::NaiveSign>{}, ext);
      case BottomFriction::Off:
        return f(std::integral_constant<BottomFriction, BottomFriction::Off>{}, ext);
    }
  };
  if (external)
    with_law(std::true_type{});
  else
    with_law(std::false_type{});
}

// Bits of a double as a signed integer. For non-negative numbers the
// integer order is the numeric order, so a maximum over squared distances
// can be taken on integers, which vectorises; a NaN (above +inf in bits) is
// mapped to 0 so that, as with `if (d2 > max)`, it never becomes the maximum.
[[gnu::always_inline]] inline std::int64_t nonnegative_order_bits(double d2) {
  constexpr std::int64_t kInfBits = 0x7ff0000000000000LL;
  const std::int64_t b = std::bit_cast<std::int64_t>(d2);
  return b > kInfBits ? 0 : b;
}

// True when v is neither infinite nor NaN, from the exponent bits (an
// integer test, so it vectorises).
[[gnu::always_inline]] inline bool finite_bits(double v) {
  constexpr std::uint64_t kExp = 0x7ff0000000000000ULL;
  return (std::bit_cast<std::uint64_t>(v) & kExp) != kExp;
}

// V-wide load and store at p (one double, or two adjacent ones for Lane2).
template <class V>
[[gnu::always_inline]] inline V load(const double* p) {
  if constexpr (std::is_same_v<V, double>) {
    return *p;
  } else {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
}
template <class V>
[[gnu::always_inline]] inline void store(double* p, V v) {
  if constexpr (std::is_same_v<V, double>)
    *p = v;
  else
    std::memcpy(p, &v, sizeof v);
}

// Lanes in V.
template <class V>
constexpr std::int32_t kLanes = sizeof(V) / sizeof(double);

// Acceleration of disks i.. (one per lane) from the gathered contact force
// and, where set, the external force (every force but the bottom friction).
template <bool kExternal, class V>
[[gnu::always_inline]] inline void disk_acceleration(std::int32_t i, const double* __restrict fx,
                                                     const double* __restrict fy,
                                                     const double* __restrict ext_fx,
                                                     const double* __restrict ext_fy,
                                                     const double* __restrict inv_mass, V& ax,
                                                     V& ay) {
  ax = load<V>(fx + i);
  ay = load<V>(fy + i);
  if constexpr (kExternal) {
    ax += load<V>(ext_fx + i);
    ay += load<V>(ext_fy + i);
  }
  const V im = load<V>(inv_mass + i);
  ax *= im;
  ay *= im;
}

// The first half kick of disks i.. from velocity (vx, vy) to v(t+dt/2),
// left in (vx, vy) and stored in (vhx, vhy), and the full-step prediction
// v~ (a second half kick with the same acceleration), stored in (vpx, vpy).
template <BottomFriction kLaw, class V>
[[gnu::always_inline]] inline void first_kick(std::int32_t i, V& vx, V& vy, V ax, V ay, double h,
                                              double friction, double* __restrict vhx,
                                              double* __restrict vhy, double* __restrict vpx,
                                              double* __restrict vpy) {
  half_kick<kLaw>(vx, vy, ax, ay, h, friction);
  V px = vx, py = vy;
  half_kick<kLaw>(px, py, ax, ay, h, friction);
  store(vhx + i, vx);
  store(vhy + i, vy);
  store(vpx + i, px);
  store(vpy + i, py);
}

// Phase A for mobile disks [i0, i1): the first half kick to v(t+dt/2), the
// full-step prediction v~ (a second half kick with the same acceleration),
// the drift, and the largest squared displacement since the last list
// build. kPredicted: the kicks were done by the last step's kick_loop
// (kAhead), from the same forces and with the same arithmetic; only the
// drift is left. Returns the bits of that maximum (nonnegative_order_bits); sets
// bad_out when a new position is not finite or beyond a wall line.
//
// V is double, or Lane2 in the portable build (two disks per iteration; the
// x86-64-v3 build vectorises the double form itself). i1 - i0 must be a
// multiple of the lanes.
template <BottomFriction kLaw, bool kExternal, bool kPredicted, class V>
std::int64_t kick_drift_loop(std::int32_t i0, std::int32_t i1, const double* __restrict fx,
                             const double* __restrict fy, const double* __restrict ext_fx,
                             const double* __restrict ext_fy, const double* __restrict inv_mass,
                             const double* __restrict vx, const double* __restrict vy,
                             double* __restrict vhx, double* __restrict vhy, double* __restrict vpx,
                             double* __restrict vpy, double* __restrict x, double* __restrict y,
                             const double* __restrict xref, const double* __restrict yref,
                             const double h, const double step_dt, const double friction,
                             const double box, const double half_box, const bool walls,
                             const double wall_y, int& bad_out) {
  std::int64_t maxbits = 0;
  int bad = 0;
  // Lane2: the largest d^2 and the bad lanes kept in registers, read once
  // after the loop (lane_max_of_numbers keeps a NaN out of the maximum, as
  // nonnegative_order_bits does).
  [[maybe_unused]] V lane_max{};
  [[maybe_unused]] decltype(V{} > V{}) lane_bad{};
  // Each iteration touches only element i of each array: no dependence
  // between iterations (the restrict qualifiers do not survive inlining, and
  // without this the compiler gives up at its limit of run-time alias checks).
#pragma GCC ivdep
  for (std::int32_t i = i0; i < i1; i += kLanes<V>) {
    V hx, hy;
    if constexpr (kPredicted) {
      hx = load<V>(vhx + i);
      hy = load<V>(vhy + i);
    } else {
      V ax, ay;
      disk_acceleration<kExternal>(i, fx, fy, ext_fx, ext_fy, inv_mass, ax, ay);
      hx = load<V>(vx + i);
      hy = load<V>(vy + i);
      first_kick<kLaw>(i, hx, hy, ax, ay, h, friction, vhx, vhy, vpx, vpy);
    }
    const V xs = load<V>(x + i) + step_dt * hx;
    const V xn = select(xs >= half_box, xs - box, select(xs < -half_box, xs + box, xs));
    store(x + i, xn);
    const V yn = load<V>(y + i) + step_dt * hy;
    store(y + i, yn);
    const V ddx = minimum_image(xn - load<V>(xref + i), box, half_box),
            ddy = yn - load<V>(yref + i);
    const V d2 = ddx * ddx + ddy * ddy;
    const V check = xn + yn;
    if constexpr (std::is_same_v<V, double>) {
      const std::int64_t b = nonnegative_order_bits(d2);
      maxbits = b > maxbits ? b : maxbits;
      bad |= !finite_bits(check);
      bad |= walls & (std::fabs(yn) > wall_y);
    } else {
      lane_max = lane_max_of_numbers(d2, lane_max);
      lane_bad |= lane_not_finite(check);
      if (walls) lane_bad |= lane_fabs(yn) > wall_y;
    }
  }
  if constexpr (!std::is_same_v<V, double>) {
    const std::int64_t b0 = nonnegative_order_bits(lane_max[0]),
                       b1 = nonnegative_order_bits(lane_max[1]);
    maxbits = b0 > b1 ? b0 : b1;
    bad |= any_lane(lane_bad);
  }
  bad_out |= bad;
  return maxbits;
}

// Phase E, second part, for mobile disks [i0, i1): the second half kick
// from v(t+dt/2) with the gathered forces, the spin update, and the
// watchdog (a velocity or force not finite; the positions, and the wall
// lines, were checked after this step's drift). Returns 1 when the watchdog
// trips. kAhead: also the next step's first half kick and prediction (v(t +
// 3dt/2), its v~, and the spins'), which kick_drift_loop would compute
// from these same forces: within a run nothing changes them in between.
// Not across runs, since a caller may set an external force between two.
// Nothing reads v(t+dt), omega(t+dt) and the torque within a run but the
// next step's first kick, which kAhead does here from the registers: so
// kAhead does not store them (four arrays fewer written per step); the
// run's last step, which does not kick ahead, stores them for the caller
// and the next run. (diagnose then finds a non-finite velocity in vhx,
// vhy, which a non-finite v(t+dt) makes non-finite.)
template <BottomFriction kLaw, bool kExternal, bool kRot, bool kAhead, class V>
int kick_loop(std::int32_t i0, std::int32_t i1, const double* __restrict fx,
              const double* __restrict fy, const double* __restrict spin_sum,
              const double* __restrict ext_fx, const double* __restrict ext_fy,
              const double* __restrict inv_mass, double* __restrict vhx, double* __restrict vhy,
              double* __restrict vpx, double* __restrict vpy, double* __restrict vx,
              double* __restrict vy, const double* __restrict radius, double* __restrict omh,
              double* __restrict omp, const double* __restrict inv_inertia,
              double* __restrict torque, double* __restrict omega, const double h,
              const double friction) {
  int bad = 0;
  [[maybe_unused]] decltype(V{} > V{}) lane_bad{};  // Lane2, Lane4: the lanes that tripped
  // As in kick_drift_loop: each iteration touches only element i of each
  // array. On double (the x86-64-v3 build's last disks of a share, which
  // the compiler vectorises) the compiler otherwise stops at its limit of
  // run-time alias checks for the forms that also kick ahead.
#pragma GCC ivdep
  for (std::int32_t i = i0; i < i1; i += kLanes<V>) {
    const V sx = load<V>(fx + i), sy = load<V>(fy + i);
    V ax, ay;
    disk_acceleration<kExternal>(i, fx, fy, ext_fx, ext_fy, inv_mass, ax, ay);
    V nvx = load<V>(vhx + i), nvy = load<V>(vhy + i);
    half_kick<kLaw>(nvx, nvy, ax, ay, h, friction);
    if constexpr (!kAhead) {
      store(vx + i, nvx);
      store(vy + i, nvy);
    } else {
      V hx = nvx, hy = nvy;
      first_kick<kLaw>(i, hx, hy, ax, ay, h, friction, vhx, vhy, vpx, vpy);
    }
    if constexpr (kRot) {
      const V tq = -load<V>(radius + i) * load<V>(spin_sum + i);
      const V iin = load<V>(inv_inertia + i);
      const V om = load<V>(omh + i) + h * tq * iin;
      if constexpr (!kAhead) {
        store(torque + i, tq);
        store(omega + i, om);
      } else {
        const V a = tq * iin;
        const V oh = om + h * a;
        store(omh + i, oh);
        store(omp + i, oh + h * a);
      }
    }
    const V check = nvx + nvy + sx + sy;
    if constexpr (std::is_same_v<V, double>)
      bad |= !finite_bits(check);
    else
      lane_bad |= lane_not_finite(check);
  }
  if constexpr (!std::is_same_v<V, double>) bad |= any_lane(lane_bad);
  return bad;
}

// Runs loop(V, i0, i1) over [i0, i1): on Lane2 for the even part in the
// portable build, on double for the rest (and everywhere in the x86-64-v3
// build, which vectorises the double form).
template <class F>
[[gnu::always_inline]] inline auto split_lanes(std::int32_t i0, std::int32_t i1, F&& loop) {
  if constexpr (!kVectorisedLoops) {
    const std::int32_t mid = i0 + ((i1 - i0) & ~1);
    const auto a = loop(Lane2{}, i0, mid);
    const auto b = loop(0.0, mid, i1);
    return std::make_pair(a, b);
  } else {
    return std::make_pair(loop(0.0, i0, i1), decltype(loop(0.0, i0, i1)){});
  }
}

// As split_lanes, but the x86-64-v3 build runs the bulk on Lane4 (four
// disks per iteration, written out so that a group can branch: see
// bottom_friction_stick) and the last one to three disks on double.
template <class F>
[[gnu::always_inline]] inline auto split_wide_lanes(std::int32_t i0, std::int32_t i1, F&& loop) {
#if defined(__AVX2__)
  const std::int32_t mid = i0 + ((i1 - i0) & ~3);
  const auto a = loop(Lane4{}, i0, mid);
  const auto b = loop(0.0, mid, i1);
  return std::make_pair(a, b);
#else
  return split_lanes(i0, i1, loop);
#endif
}

inline std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

struct alignas(64) ThreadSlot {
  double max_disp2 = 0.0;
  int overlap_flag = 0;  // pair forces: an overlap beyond its limit
  int drift_flag = 0;    // kick + drift: a position not finite or beyond a wall line
  int bad_flag = 0;      // second kick: a velocity or force not finite
  // How fast this thread is at each kind of work (compute_shares): the time
  // it spent, s, and the work units it did, over timed_steps steps since its
  // rates were last taken, on its rows' pair forces and intruder contacts
  // (phases C + D) and on its disks' gather, kick and kick + drift (E and
  // A); not waiting at barriers or building lists.
  double busy_rows = 0.0, busy_disks = 0.0;
  double done_rows = 0.0, done_disks = 0.0;
  std::int64_t timed_steps = 0;
  // Far pairs (slots of the far block) found touching in this step's pair
  // forces, for the gather.
  std::vector<std::int32_t> far_touching;
  std::int64_t far_contacts = 0;  // their number, summed over the steps
};

constexpr int kErrNone = 0;

// Per disk, the pairs its gather sums, in the sum order (the pairs where it
// is the partner j, ascending owner, then its own row, ascending j), padded
// to kGatherWidth with the slot after the last pair, whose forces are +0.0.
// The gather of a large system reads a fixed number of slots per disk
// instead of looping over the list (gather_padded); pairs beyond
// kGatherWidth (a disk touching more than six others) are read from the
// list itself. `partner` is how many of the slots hold partner pairs
// (their fx, fy enter with the opposite sign) and `total` how many pairs
// the disk has (at most 255).
constexpr int kGatherWidth = 6;
struct GatherSlots {
  std::vector<std::int32_t> pair;     // n * kGatherWidth
  std::vector<std::uint8_t> partner;  // 0 ... kGatherWidth
  std::vector<std::uint8_t> total;
  void resize(std::int32_t n) {
    pair.resize(static_cast<std::size_t>(n) * kGatherWidth);
    partner.resize(static_cast<std::size_t>(n));
    total.resize(static_cast<std::size_t>(n));
  }
};

// mask[c][k]: the sign bits of both lanes where slot k of a disk with c
// partner pairs among its slots holds one (k < c), else zero; a table, so
// that the gather computes no mask.
struct PartnerSignTable {
  Mask2 mask[kGatherWidth + 1][kGatherWidth];
  constexpr PartnerSignTable() : mask{} {
    constexpr auto kSign = static_cast<std::int64_t>(0x8000000000000000ULL);
    for (int c = 0; c <= kGatherWidth; ++c)
      for (int k = 0; k < kGatherWidth; ++k) {
        const std::int64_t v = k < c ? kSign : 0;
        mask[c][k] = Mask2{v, v};
      }
  }
};
constexpr PartnerSignTable kPartnerSign;

}  // namespace sim_detail

using namespace sim_detail;

// Pair kinematics shared by the disk-disk and intruder-disk loops: the
// minimum-image separation (dx, dy) from j to i, the full-step velocity
// difference (dvx, dvy), the half-step one (dhx, dhy) and, with rotation,
// the spin terms r_i w_i + r_j w_j at the full and half step.
// V is double, or Lane2 for two pairs at once (dem/lanes.h).
// r_eff = r_i r_j / (r_i + r_j) is set only for a law that reads it.
template <class V = double>
struct PairInput {
  V dx, dy, rc, dvx, dvy, dhx, dhy, spin_full, spin_half, r_eff;
};

template <class V = double>
struct PairOutput {
  V fx, fy, ft, overlap;
};

// Evaluates one pair whether or not it touches: everything is computed and
// the result of a pair that does not touch (r >= r_i + r_j) is replaced by
// zero force and a zero spring by mask selects. In a flowing bed about a
// third of the listed pairs are open and which ones changes every step, so
// a branch on the contact test mispredicts often; computing the open pairs
// costs less. The distance of an open pair is positive, so its square root
// and division are finite and the discarded values are harmless. For a
// touching pair the arithmetic is the same as a branching evaluation.
template <class Law, class V>
[[gnu::always_inline]] inline auto evaluate_pair(const Law& law, const PairInput<V>& in, double dt,
                                                 V& xi, PairOutput<V>& out) {
  const V r2 = in.dx * in.dx + in.dy * in.dy;
  const auto touching = r2 < in.rc * in.rc;
  const V r = lane_sqrt(r2);
  const V inv_r = 1.0 / r;
  const V nx = in.dx * inv_r, ny = in.dy * inv_r;
  const V tx = -ny, ty = nx;
  BasicContactKinematics<V> k;
  k.overlap = in.rc - r;
  k.vn = in.dvx * nx + in.dvy * ny;
  k.vt = in.dvx * tx + in.dvy * ty - in.spin_full;
  k.dxi = dt * (in.dhx * tx + in.dhy * ty - in.spin_half);
  if constexpr (Law::kUsesEffectiveRadius) k.r_eff = in.r_eff;
  V spring = xi;
  const BasicContactForce<V> f = law.evaluate(k, spring);
  xi = select(touching, spring, V{});
  out.fx = select(touching, f.fn * nx + f.ft * tx, V{});
  out.fy = select(touching, f.fn * ny + f.ft * ty, V{});
  out.ft = select(touching, f.ft, V{});
  out.overlap = select(touching, k.overlap, V{});
  return touching;
}

// The input of a disk pair (of two, one per lane, for V = Lane2), read
// through at_i(a) and at_j(a), the values of per-disk array a at the pair's
// i and j; ri and rj receive the radii. kReff: the law reads r_eff.
template <bool kRot, bool kReff, class V, class AtI, class AtJ>
[[gnu::always_inline]] inline PairInput<V> disk_pair_input(
    AtI at_i, AtJ at_j, const double* __restrict X, const double* __restrict Y,
    const double* __restrict R, const double* __restrict VPX, const double* __restrict VPY,
    const double* __restrict VHX, const double* __restrict VHY, const double* __restrict OMP,
    const double* __restrict OMH, const double box, const double half_box, V& ri, V& rj) {
  ri = at_i(R);
  rj = at_j(R);
  PairInput<V> in;
  in.dx = minimum_image(at_i(X) - at_j(X), box, half_box);
  in.dy = at_i(Y) - at_j(Y);
  in.rc = ri + rj;
  in.dvx = at_i(VPX) - at_j(VPX);
  in.dvy = at_i(VPY) - at_j(VPY);
  in.dhx = at_i(VHX) - at_j(VHX);
  in.dhy = at_i(VHY) - at_j(VHY);
  if constexpr (kRot) {
    in.spin_full = ri * at_i(OMP) + rj * at_j(OMP);
    in.spin_half = ri * at_i(OMH) + rj * at_j(OMH);
  } else {
    in.spin_full = V{};
    in.spin_half = V{};
  }
  if constexpr (kReff) in.r_eff = ri * rj / in.rc;
  return in;
}

// One flat loop over the pairs q0..q1 of the half list: i and j are both
// read through index arrays, so the body is the same for every pair and has
// no branch; an x86-64-v3 build vectorises it with gathers (each lane is one
// pair, so the arithmetic per pair is unchanged and no sum is reordered). A
// free function of restrict-qualified arrays, so the compiler knows the
// outputs alias nothing it reads. Returns 1 when an overlap exceeds its limit.

struct Simulation::Impl {
  Scene scene;
  DynamicsParams p;
  // The contact law Law (the one p.contact.law names: advance picks it)
  // with this run's parameters.
  template <class Law>
  Law contact_law() const {
    return Law::from(p.contact);
  }
  double dt = 0, hdt = 0, mu_g = 0;
  int threads = 1;

  std::int32_t n = 0;  // disks: mobile + wall
  std::int64_t n_mobile = 0;
  int ni = 0;
  double lx = 0, half_lx = 0, ly = 0, half_ly = 0;
  double max_disk_radius = 0;
  double overlap_limit = 0;  // 2 * max_overlap_fraction: compared with overlap / min(r_i, r_j)

  // Hot disk data (structure of arrays, id order).
  std::vector<double> x, y, vx, vy, vhx, vhy, vpx, vpy, fx, fy, radius, inv_mass;
  std::vector<std::uint8_t> fixed;
  std::vector<double> omega, omh, omp, torque, inv_inertia;  // rotation only
  std::vector<double> ext_fx, ext_fy;
  bool has_external = false;
  // Intruder contact forces and tangential forces on the disks, written by
  // phase D and consumed (and zeroed) by E; nonzero only at candidates.
  std::vector<double> from_intruder_fx, from_intruder_fy, from_intruder_ft;
  std::vector<double> spin_sum;  // rotation: gathered tangential forces, phase E

  // Cold disk data.
  std::vector<double> mass;
  std::vector<std::int32_t> species;

  // Intruders.
  std::vector<double> ix, iy, ivx, ivh, ivp, ifx, ify, iradius, imass;
  std::vector<std::int64_t> iimage;
  std::vector<double> ifx_sum, ify_sum;
  std::int64_t isum_steps = 0;
  double drag_force = 0;  // F_drag on each intruder, k_n d

  // Neighbour data: the candidate list (skin neighbor_skin, from the grid)
  // and the contact list drawn from it (skin contact_skin), in the two
  // blocks below.
  CellGrid grid;
  HalfList cand_list;
  std::vector<double> cand_xi;  // the springs in candidate slots, through a draw or a build
  // The contact list (the candidate pairs within contact_skin of touching
  // at its draw) in two blocks, both drawn by split_half_list: the near
  // list, the pairs within touch_skin of touching, over which the pair loop
  // and the gather run, with their springs; and the far block, the others,
  // open at the draw, tested for contact every step and evaluated only when
  // touching (far_live: touching at the last test, so that its spring and
  // forces may be nonzero). near_from and far_from: their candidate slots;
  // cand_slot: each candidate pair's slot in the pair-force arrays.
  HalfList near, far;
  std::vector<double> near_xi, far_xi;
  std::vector<std::int32_t> near_from, far_from, cand_slot;
  // far_hit: scratch of the test (int32, so that its loop runs at the
  // width of the indices).
  std::vector<std::int32_t> far_live, far_hit;
  std::int32_t near_pairs = 0, far_pairs = 0;
  // The pair forces on the owner i of each pair: near pairs at [0,
  // near_pairs), far ones after them, and one more that stays +0.0 (the
  // padding of gather_slots, and the slot of a candidate pair out of the
  // contact list).
  std::vector<double> pfx, pfy, pft;
  GatherSlots gather_slots;
  // The gather reads gather_slots: more than padded_gather_min_disks disks
  // per thread (set once; a smaller team than p.threads changes only the
  // speed).
  bool padded_gather = false;
  std::vector<double> xref, yref;            // positions when the contact list was drawn
  std::vector<double> xref_cand, yref_cand;  // positions when the candidate list was built
  double cand_disp = 0;  // largest displacement since the candidate build, at the last draw, d
  // Skin of the contact list for the present candidate list: contact_skin,
  // or neighbor_skin when draws would come too often to pay (the contact
  // list is then the candidate list, drawn once per build).
  double contact_skin_now = 0;
  std::int64_t step_at_build = 0, draws_at_build = 0;
  ListScratch scratch;
  // Thread t computes the pairs of rows [share[t], share[t + 1]) (and the
  // intruder contacts of those disks) and kicks and gathers disks
  // [disk_share[t], disk_share[t + 1]) (compute_shares).
  std::vector<std::int32_t> share, disk_share;
  StepBarrier step_barrier;  // the two per step (dem/barrier.h)
  // For each kind of share: the work units of each thread's share when it
  // was set, and each thread's rate in work units per second, smoothed over
  // the intervals between settings (0 until measured).
  struct ShareTiming {
    std::vector<std::int64_t> work;
    std::vector<double> rate;
  };
  ShareTiming row_timing, disk_timing;
  struct IntruderContacts {
    std::vector<std::int32_t> cand, cand_old;
    std::vector<double> xi, xi_old, fx, fy, ft;
  };
  std::vector<IntruderContacts> ic;
  std::vector<double> ixref;
  double disp_at_intruder_build = 0;
  std::int64_t rebuilds = 0;  // candidate list builds
  std::int64_t draws = 0;     // contact list draws (one at each build, and between)

  double time = 0;
  std::int64_t step = 0;

  std::vector<ThreadSlot> slots;

  Impl(const Scene& s, const DynamicsParams& prm, const State& st);

  DiskArrays arrays() const { return {x.data(), y.data(), radius.data(), fixed.data(), n, lx}; }
  double intruder_acceleration(int k) const;
  void kick_drift(std::int32_t i0, std::int32_t i1, ThreadSlot& slot, bool predicted);
  void intruder_kick_drift(double& idisp);
  void rebuild_disks();  // collective: candidate list, then the contact list
  void draw_contacts(bool fresh_candidates, double dmax);  // collective
  void fill_gather_slots(std::int32_t i0, std::int32_t i1);
  // The spring of candidate pair q (zero out of the contact list).
  double spring(std::int32_t q) const {
    const std::int32_t e = cand_slot[q];
    return e < near_pairs ? near_xi[e]
                          : (e < near_pairs + far_pairs ? far_xi[e - near_pairs] : 0.0);
  }
  double candidate_displacement() const;
  void choose_contact_skin();
  void compute_shares(int nt);
  void rebuild_intruders();
  template <bool kRot, class Law>
  void pair_forces(std::int32_t i0, std::int32_t i1, ThreadSlot& slot);  // rows [i0, i1)
  template <bool kRot, class Law>
  int far_pair_forces(std::int32_t k0, std::int32_t k1, ThreadSlot& slot);  // the overlap flag
  template <bool kRot>
  void gather_all_pairs(std::int32_t i);
  template <bool kRot, class Law>
  int intruder_contacts(std::int32_t i0, std::int32_t i1);  // returns the overlap flag
  void intruder_totals();
  // team: the slots of the threads whose pair forces this gathers
  // (their far_touching).
  // The mobile disks of the disk share [i0, i1) are [i0, mobile_end(i0, i1)):
  // none in a share of wall disks only (the lane splits take an end >= i0).
  std::int32_t mobile_end(std::int32_t i0, std::int32_t i1) const {
    return std::max(i0, std::min<std::int32_t>(i1, static_cast<std::int32_t>(n_mobile)));
  }
  template <bool kRot>
  void gather_kick(std::int32_t i0, std::int32_t i1, ThreadSlot& slot, const ThreadSlot* team,
                   int team_size, bool ahead);
  void intruder_kick();
  void advance(std::int64_t steps);
  template <bool kRot, class Law>
  void advance_impl(std::int64_t steps);
  void initial_forces();
  [[noreturn]] void diagnose(std::int64_t at_step) const;
  void restore_springs(const std::vector<TangentialSpring>& springs);
};

}  // namespace granudrag::dem
