// DEM integrator (paper Eqs. 1-3) with bumpy walls, intruders and bottom
// friction.
//
// Integrator: "synchronised" velocity Verlet.
//   Plain velocity Verlet as in LAMMPS evaluates the velocity-dependent
//   forces (dashpots, tangential spring increment) with the half-step
//   velocity v(t+dt/2) while positions are at t+dt. For a dissipative force
//   that is a first-order error, and Vyas et al. (Comput. Phys. Commun. 310,
//   109524, 2025) show it becomes unphysical with static friction once the
//   size ratio exceeds ~3 (ours is D/d = 10): the light disk's half-step
//   velocity lags its full-step value by dt/2 a, and a is large for a small
//   disk pressed by a large body. Here every quantity entering the force at
//   t+dt is taken at t+dt:
//     * positions x(t+dt) (exact Verlet drift);
//     * velocities: the full-step estimate v~ = v(t+dt/2) + dt/2 a(t), with
//       the bottom friction applied to it as to the real half kick, so a
//       stuck disk presents exactly zero velocity to its dashpots. This is
//       the Groot-Warren predictor with lambda = 1; it is second order,
//       where lambda = 1/2 (LAMMPS) is first order for dashpots;
//     * the tangential spring advances by dt v_t(t+dt/2), the exact relative
//       tangential displacement of the two disks over the step, so xi always
//       measures the displacement the positions actually underwent.
//   The head-on and no-damping tests measure the resulting orders.
//
// Bottom friction (Eq. 1, second line): Coulomb friction is set-valued at
// v = 0, so it is integrated implicitly: each half kick forms the trial
// velocity v* from all other forces and then either stops the disk
// (|v*| <= mu_b g dt/2: v = 0 exactly) or removes mu_b g dt/2 along v*. A
// disk under a force below mu_b m g therefore never moves, and a sliding
// disk decelerates at exactly mu_b g. The explicit sign law is available
// (BottomFriction::NaiveSign) for comparison; it jitters around v = 0.
//
// Parallel structure: one OpenMP team per chunk of steps; each thread owns a
// contiguous share of rows and one of disks (compute_shares: each cut so
// that every thread takes the same time over it, from the threads'
// measured rates), which with the packer's spatial numbering are bands of
// the box; two barriers per step (dem/barrier.h) between the phases
//   A kick + drift of the disk share (+ displacement for the skin; after
//     the first step of a run only the drift: E did the kicks)   | barrier
//   B neighbour rebuild when a disk may have moved half the skin (all
//     threads; new shares)
//   C disk-disk pair forces of the row share (one per pair, into pair
//     arrays): the near list's over the flat pair loop, then the far
//     block's, tested for contact and evaluated only where they touch
//     (far_pair_forces)
//   D intruder contacts of the row share's disks                   | barrier
//   E per-disk gather in ascending partner id (over the near list, or
//     over fixed slots per disk in a large system: gather_padded; a disk
//     with a touching far pair again over all its pairs), then the
//     second half kick, of the disk share, and, but in a run's last step,
//     the next step's first half kick and prediction from the same forces
//     (one pass over the disks fewer per step); the last thread sums and
//     moves the intruders
// and none after E: the next A of a thread reads only the disks it kicked.
// A thread thus reads another's data only across its band's edges: on two
// cores a step's cost is set by how many cache lines cross between them.
// No floating-point sum depends on the thread count.
//
// Speed: the three per-step loops (kick + drift, pair forces, kick) are free
// functions over restrict-qualified arrays with no branch in their bodies:
// outcomes that vary from element to element (touching, sliding, stuck on
// the bottom, wrapped across the boundary) are mask selects (dem/select.h).
// The pair loop runs flat over the pairs of the half list. With
// GRANUDRAG_ARCH=x86-64-v3 the compiler vectorises the pair loop and the
// kick + drift, four elements per instruction, and the second kick runs on
// Lane4, written out so that a group of four disks that all stay stuck on
// the bottom can skip the friction's square root and division (one branch
// per group, bottom_friction_stick). The portable build (SSE2 only) runs
// all three on Lane2, two elements per instruction, written out since the
// compiler does not vectorise the pair loop's indexed loads there
// (dem/lanes.h). Each lane does the arithmetic of one element in the same
// order, so the bits are those of a one-element-at-a-time loop in every
// build.
#include "dem/simulation.h"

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
#include "dem/contact_law.h"
#include "dem/neighbor.h"

namespace granudrag::dem {

InstabilityError::InstabilityError(std::int64_t step, std::int64_t particle,
                                   const std::string& cause)
    : std::runtime_error("dem: instability at step " + std::to_string(step) + ", particle " +
                         std::to_string(particle) + ": " + cause),
      step_(step),
      particle_(particle),
      cause_(cause) {}

namespace {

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
// (93% of the disks of the 64k bed of bench_scaling), and its disks, in cell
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

std::string num(double v) {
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

}  // namespace

struct Simulation::Impl {
  Scene scene;
  DynamicsParams p;
  LinearSpringDashpot law;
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
  double drag = 0;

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
  template <bool kRot>
  void pair_forces(std::int32_t i0, std::int32_t i1, ThreadSlot& slot);  // rows [i0, i1)
  template <bool kRot>
  int far_pair_forces(std::int32_t k0, std::int32_t k1, ThreadSlot& slot);  // the overlap flag
  template <bool kRot>
  void gather_all_pairs(std::int32_t i);
  template <bool kRot>
  int intruder_contacts(std::int32_t i0, std::int32_t i1);  // returns the overlap flag
  void intruder_totals();
  // team: the slots of the threads whose pair forces this gathers
  // (their far_touching).
  template <bool kRot>
  void gather_kick(std::int32_t i0, std::int32_t i1, ThreadSlot& slot, const ThreadSlot* team,
                   int team_size, bool ahead);
  void intruder_kick();
  void advance(std::int64_t steps);
  template <bool kRot>
  void advance_impl(std::int64_t steps);
  void initial_forces();
  [[noreturn]] void diagnose(std::int64_t at_step) const;
  void restore_springs(const std::vector<TangentialSpring>& springs);
};

Simulation::Impl::Impl(const Scene& s, const DynamicsParams& prm, const State& st)
    : scene(s), p(prm) {
  validate_scene(scene);
  dt = resolve_time_step(scene, p);
  hdt = 0.5 * dt;
  mu_g = p.mu_bottom * p.gravity;
  law = LinearSpringDashpot::from(p.contact);
  threads = std::max(1, p.threads);
  drag = p.drag_force;
  if (!(p.neighbor_skin > 0) || !(p.intruder_skin > 0))
    throw std::invalid_argument("dem: neighbor_skin and intruder_skin must be positive (d)");
  p.contact_skin = resolve_contact_skin(p);
  if (!(p.contact_skin > 0) || !(p.contact_skin <= p.neighbor_skin))
    throw std::invalid_argument("dem: contact_skin = " + num(p.contact_skin) +
                                " d must lie in (0, neighbor_skin = " + num(p.neighbor_skin) +
                                " d], or be 0 for neighbor_skin / 5");
  if (p.contact_draw_min_steps < 0)
    throw std::invalid_argument("dem: contact_draw_min_steps = " +
                                std::to_string(p.contact_draw_min_steps) + " must be >= 0");
  if (!(p.touch_skin >= 0) || !std::isfinite(p.touch_skin))
    throw std::invalid_argument("dem: touch_skin = " + num(p.touch_skin) +
                                " d must be finite and >= 0");
  if (p.padded_gather_min_disks < 0)
    throw std::invalid_argument("dem: padded_gather_min_disks = " +
                                std::to_string(p.padded_gather_min_disks) + " must be >= 0");
  contact_skin_now = p.contact_skin;
  if (!(p.max_overlap_fraction > 0))
    throw std::invalid_argument("dem: max_overlap_fraction must be positive");
  overlap_limit = 2.0 * p.max_overlap_fraction;

  const std::size_t total = st.size();
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("dem: state is inconsistent with the scene: " + what);
  };
  need(st.y.size() == total && st.vx.size() == total && st.vy.size() == total &&
           st.fx.size() == total && st.fy.size() == total && st.radius.size() == total &&
           st.mass.size() == total && st.species.size() == total && st.kind.size() == total,
       "per-particle arrays differ in length");
  need(std::fabs(st.lx - scene.lx) <= 1e-12 * scene.lx &&
           std::fabs(st.ly - scene.ly) <= 1e-12 * scene.ly,
       "box differs");
  n_mobile = st.count(Kind::Mobile);
  const std::int64_t n_wall = st.count(Kind::Wall);
  ni = static_cast<int>(st.count(Kind::Intruder));
  need(n_mobile == scene.n_small + scene.n_large, "mobile count " + std::to_string(n_mobile));
  need(n_wall == wall_count(scene), "wall count " + std::to_string(n_wall));
  need(ni == scene.n_intruders, "intruder count " + std::to_string(ni));
  for (std::size_t k = 0; k < total; ++k) {
    const auto expect = k < static_cast<std::size_t>(n_mobile)            ? Kind::Mobile
                        : k < static_cast<std::size_t>(n_mobile + n_wall) ? Kind::Wall
                                                                          : Kind::Intruder;
    need(st.kind[k] == static_cast<std::int32_t>(expect),
         "ids must be ordered mobile, wall, intruder");
  }
  need(st.intruder_image.size() == static_cast<std::size_t>(ni), "intruder_image size");
  const bool state_rot = !st.omega.empty();
  need(!state_rot || (st.omega.size() == total && st.torque.size() == total), "omega/torque size");

  lx = scene.lx;
  half_lx = 0.5 * lx;
  ly = scene.ly;
  half_ly = 0.5 * ly;
  n = static_cast<std::int32_t>(n_mobile + n_wall);
  const std::size_t un = static_cast<std::size_t>(n);
  x.assign(st.x.begin(), st.x.begin() + n);
  y.assign(st.y.begin(), st.y.begin() + n);
  vx.assign(st.vx.begin(), st.vx.begin() + n);
  vy.assign(st.vy.begin(), st.vy.begin() + n);
  fx.assign(st.fx.begin(), st.fx.begin() + n);
  fy.assign(st.fy.begin(), st.fy.begin() + n);
  radius.assign(st.radius.begin(), st.radius.begin() + n);
  mass.assign(st.mass.begin(), st.mass.begin() + n);
  species.assign(st.species.begin(), st.species.begin() + n);
  vhx.assign(un, 0.0);
  vhy.assign(un, 0.0);
  vpx.assign(un, 0.0);
  vpy.assign(un, 0.0);
  fixed.assign(un, 0);
  inv_mass.assign(un, 0.0);
  for (std::int32_t i = 0; i < n; ++i) {
    fixed[i] = i >= n_mobile ? 1 : 0;
    if (!fixed[i]) {
      need(st.mass[i] > 0, "mass of disk " + std::to_string(i));
      inv_mass[i] = 1.0 / st.mass[i];
    } else {
      vx[i] = vy[i] = 0.0;  // wall disks never move
    }
    max_disk_radius = std::max(max_disk_radius, radius[i]);
  }
  from_intruder_fx.assign(un, 0.0);
  from_intruder_fy.assign(un, 0.0);
  if (p.rotation) {
    omega.assign(un, 0.0);
    torque.assign(un, 0.0);
    if (state_rot) {
      std::copy(st.omega.begin(), st.omega.begin() + n, omega.begin());
      std::copy(st.torque.begin(), st.torque.begin() + n, torque.begin());
    }
    omh.assign(un, 0.0);
    omp.assign(un, 0.0);
    inv_inertia.assign(un, 0.0);
    for (std::int32_t i = 0; i < n; ++i)
      if (!fixed[i]) inv_inertia[i] = 2.0 / (mass[i] * radius[i] * radius[i]);
    from_intruder_ft.assign(un, 0.0);
    spin_sum.assign(un, 0.0);
  }
  for (int k = 0; k < ni; ++k) {
    const std::size_t g = un + k;
    ix.push_back(st.x[g]);
    iy.push_back(st.y[g]);
    ivx.push_back(st.vx[g]);
    ifx.push_back(st.fx[g]);
    ify.push_back(st.fy[g]);
    iradius.push_back(st.radius[g]);
    imass.push_back(st.mass[g]);
    need(st.mass[g] > 0, "intruder mass");
  }
  if (p.intruder_motion == IntruderMotion::RigidGroup)
    for (int k = 1; k < ni; ++k)
      need(ivx[k] == ivx[0], "rigid intruder group with different velocities");
  ivh.assign(ni, 0.0);
  ivp.assign(ni, 0.0);
  iimage = st.intruder_image;
  ifx_sum.assign(ni, 0.0);
  ify_sum.assign(ni, 0.0);
  ic.resize(ni);
  time = st.time;
  step = st.step;

  // Grid over the wall band; cells hold the largest disk-disk cutoff.
  const double min_cell = 2.0 * max_disk_radius + p.neighbor_skin;
  grid.setup(lx, -half_ly - max_disk_radius, half_ly + max_disk_radius, min_cell);
  if (lx < 2.0 * min_cell)
    throw std::invalid_argument("dem: lx = " + num(lx) + " d is below twice the neighbour cutoff");
  slots.assign(threads, ThreadSlot{});
  padded_gather =
      static_cast<std::int64_t>(n) > static_cast<std::int64_t>(p.padded_gather_min_disks) * threads;

  // Lists at the current positions, then the stored springs.
  rebuild_disks();
  rebuild_intruders();
  restore_springs(st.springs);
  if (!st.forces_valid) initial_forces();
}

void Simulation::Impl::restore_springs(const std::vector<TangentialSpring>& springs) {
  for (const TangentialSpring& c : springs) {
    bool placed = false;
    if (c.j < n) {
      const auto b = cand_list.nbr.begin() + cand_list.row_start[c.i],
                 e = cand_list.nbr.begin() + cand_list.row_start[c.i + 1];
      const auto it = std::lower_bound(b, e, static_cast<std::int32_t>(c.j));
      const std::int32_t slot =
          it != e && *it == c.j ? cand_slot[it - cand_list.nbr.begin()] : near_pairs + far_pairs;
      if (slot < near_pairs) {
        near_xi[slot] = c.xi;
        placed = true;
      } else if (slot < near_pairs + far_pairs) {
        // A far pair's spring is reset at its next test if it is open.
        far_xi[slot - near_pairs] = c.xi;
        if (c.xi != 0.0) far_live[slot - near_pairs] = 1;
        placed = true;
      }
    } else if (c.j < n + ni && c.i < n) {
      IntruderContacts& k = ic[c.j - n];
      const auto it =
          std::lower_bound(k.cand.begin(), k.cand.end(), static_cast<std::int32_t>(c.i));
      if (it != k.cand.end() && *it == c.i) {
        k.xi[it - k.cand.begin()] = c.xi;
        placed = true;
      }
    }
    if (!placed)
      throw std::invalid_argument("dem: state holds a tangential spring (" + std::to_string(c.i) +
                                  ", " + std::to_string(c.j) +
                                  ") between particles that are not near each other");
  }
}

// The candidate list from the grid; the springs of the contact list move
// into it (transfer_springs: a contact list's rows are sorted like any
// list's), and the contact list is drawn from it.
void Simulation::Impl::rebuild_disks() {
#pragma omp single
  grid.bin(x.data(), y.data(), n);
  build_half_list(grid, arrays(), p.neighbor_skin, cand_list, scratch);
  transfer_springs(near, near_xi, cand_list, cand_xi, n);
  transfer_springs(far, far_xi, cand_list, cand_xi, n, true);
#pragma omp single
  {
    xref_cand = x;
    yref_cand = y;
    cand_disp = 0.0;
    choose_contact_skin();
    ++rebuilds;
  }
  draw_contacts(true, 0.0);
#pragma omp single
  draws_at_build = draws;
#pragma omp single
  compute_shares(omp_get_num_threads());
}

// The contact list, near list and far block (split_half_list), from the
// candidate list. Unless the candidate list was just built (and holds the
// springs), the springs first go back to their candidate slots, all others
// zero: a pair out of the contact list is open and its spring zero. Each
// thread does the rows of split_half_list's static range, so no barrier is
// needed between the two, and the new lists are written over the old ones,
// which split_half_list writes only after its first barrier. A far pair is
// open at the draw (beyond touch_skin of touching), so its spring and
// forces start at zero, as the pair loop would make them at this step.
// dmax: the largest displacement since the last draw, added to the
// intruder lists' bound (the reference positions move to the present ones).
void Simulation::Impl::draw_contacts(bool fresh_candidates, double dmax) {
  const auto [r0, r1] = thread_rows(n);
  if (!fresh_candidates) {
    std::fill(cand_xi.begin() + cand_list.row_start[r0], cand_xi.begin() + cand_list.row_start[r1],
              0.0);
    for (std::int32_t e = near.row_start[r0]; e < near.row_start[r1]; ++e)
      cand_xi[near_from[e]] = near_xi[e];
    for (std::int32_t k = far.row_start[r0]; k < far.row_start[r1]; ++k)
      cand_xi[far_from[k]] = far_xi[k];
  }
  split_half_list(cand_list, cand_xi, arrays(), p.touch_skin, contact_skin_now, near, near_xi,
                  near_from, far, far_from, cand_slot, scratch);
#pragma omp single
  {
    near_pairs = static_cast<std::int32_t>(near.pairs());
    far_pairs = static_cast<std::int32_t>(far.pairs());
    const auto nf = static_cast<std::size_t>(far_pairs);
    far_xi.assign(nf, 0.0);
    far_live.assign(nf, 0);
    far_hit.resize(nf);
    // The pair loop writes every near pair before the gather reads it; the
    // far ones and the one after them (the gather's padding) are +0.0.
    const auto np = static_cast<std::size_t>(near_pairs);
    pfx.resize(np + nf + 1);
    pfy.resize(np + nf + 1);
    std::fill(pfx.begin() + near_pairs, pfx.end(), 0.0);
    std::fill(pfy.begin() + near_pairs, pfy.end(), 0.0);
    if (p.rotation) {
      pft.resize(np + nf + 1);
      std::fill(pft.begin() + near_pairs, pft.end(), 0.0);
    }
    if (padded_gather) gather_slots.resize(n);
    xref = x;
    yref = y;
    disp_at_intruder_build += dmax;
    ++draws;
  }
  if (padded_gather) {
    // The slots of the static range of disks. No barrier is needed after
    // them: the gather comes after the step's second barrier (and in a
    // call outside a team, after this one).
    fill_gather_slots(r0, r1);
  }
}

// The gather's slots (GatherSlots) of the present contact list for disks
// [i0, i1). Slot k of disk i is its k-th partner pair, or a pair of its own
// row after them, or the padding, chosen by integer selects: the counts
// vary from disk to disk, and branches on them would mispredict as the
// gather's loops did.
void Simulation::Impl::fill_gather_slots(std::int32_t i0, std::int32_t i1) {
  const std::int32_t* const rs = near.row_start.data();
  const std::int32_t* const is = near.in_start.data();
  static constexpr std::int32_t kNoPairs[1] = {0};
  const std::int32_t* const ip = near.in_pair.empty() ? kNoPairs : near.in_pair.data();
  const std::int32_t padding = near_pairs + far_pairs;
  const auto last_in =
      std::max<std::int32_t>(static_cast<std::int32_t>(near.in_pair.size()) - 1, 0);
  std::int32_t* const slot = gather_slots.pair.data();
  std::uint8_t* const partner = gather_slots.partner.data();
  std::uint8_t* const total = gather_slots.total.data();
  for (std::int32_t i = i0; i < i1; ++i) {
    const std::int32_t a = is[i], c_in = is[i + 1] - a;
    const std::int32_t b = rs[i], c_all = c_in + rs[i + 1] - b;
    for (std::int32_t k = 0; k < kGatherWidth; ++k) {
      // Clamped, so that the index read is in range whichever is chosen.
      const std::int32_t in_pair = ip[std::min(a + k, last_in)];
      const std::int32_t own = b + k - c_in;
      slot[static_cast<std::size_t>(i) * kGatherWidth + k] =
          k < c_in ? in_pair : (k < c_all ? own : padding);
    }
    partner[i] = static_cast<std::uint8_t>(std::min(c_in, kGatherWidth));
    total[i] = static_cast<std::uint8_t>(std::min(c_all, 255));
  }
}

// The contact skin for the candidate list being built, from how the last
// one was used (serial). A draw costs about one step and saves a fifth of
// the pair loop's pairs, so it pays while the draws are at least
// contact_draw_min_steps apart: with contact_skin the last list's draws
// came every life / (draws + 1) steps; with the neighbour skin (one draw
// per build) they would have come every life * contact_skin / neighbor_skin
// steps (the displacement per step is the same). Which skin is used
// changes no result.
void Simulation::Impl::choose_contact_skin() {
  const std::int64_t life = step - step_at_build;
  if (rebuilds > 0 && life > 0) {
    const double interval =
        contact_skin_now < p.neighbor_skin
            ? static_cast<double>(life) / static_cast<double>(draws - draws_at_build + 1)
            : static_cast<double>(life) * p.contact_skin / p.neighbor_skin;
    contact_skin_now = interval >= static_cast<double>(p.contact_draw_min_steps) ? p.contact_skin
                                                                                 : p.neighbor_skin;
  }
  step_at_build = step;
}

// Largest displacement of a disk since the candidate build (serial). The
// maximum is taken on the bits (nonnegative_order_bits, which skips a NaN
// as std::max did), so that the x86-64-v3 build vectorises the loop: it
// runs at every draw, while the other threads wait.
double Simulation::Impl::candidate_displacement() const {
  const double* __restrict px = x.data();
  const double* __restrict py = y.data();
  const double* __restrict rx = xref_cand.data();
  const double* __restrict ry = yref_cand.data();
  const double box = lx, half_box = half_lx;
  std::int64_t maxbits = 0;
  for (std::int32_t i = 0; i < n; ++i) {
    const double dx = minimum_image(px[i] - rx[i], box, half_box), dy = py[i] - ry[i];
    const std::int64_t b = nonnegative_order_bits(dx * dx + dy * dy);
    maxbits = b > maxbits ? b : maxbits;
  }
  return std::sqrt(std::bit_cast<double>(maxbits));
}

namespace {

// Cuts [0, n) into nt contiguous shares, share t worth weight[t] / sum of
// the weights of the total work (work(i) units for item i); the work of
// each share goes to share_work.
template <class Work>
void cut_shares(std::int32_t n, int nt, const std::vector<double>& weight, Work&& work,
                std::vector<std::int32_t>& share, std::vector<std::int64_t>& share_work) {
  share.assign(static_cast<std::size_t>(nt) + 1, n);
  share[0] = 0;
  double wsum = 0.0;
  for (const double w : weight) wsum += w;
  std::int64_t total = 0;
  for (std::int32_t i = 0; i < n; ++i) total += work(i);
  std::int64_t done = 0;
  double target = static_cast<double>(total) * weight[0] / wsum;
  int t = 1;
  for (std::int32_t i = 0; i < n && t < nt; ++i) {
    done += work(i);
    while (t < nt && static_cast<double>(done) >= target) {
      share[t] = i + 1;
      target += static_cast<double>(total) * weight[t] / wsum;
      ++t;
    }
  }
  share_work.assign(static_cast<std::size_t>(nt), 0);
  for (int u = 0; u < nt; ++u)
    for (std::int32_t i = share[u]; i < share[u + 1]; ++i) share_work[u] += work(i);
}

// The weight of each thread in the next cut: its rate, done[t] work units
// in busy[t] seconds (measured[t]: over enough steps to count; else the
// old rate stands), entering a running mean (half the old value, half the
// new). A thread not yet measured counts as the mean of those that are,
// and no weight falls below a fifth of the mean, so that a thread stalled
// once by the host keeps a share. All equal before any measurement.
template <class Timing>
std::vector<double> share_weights(int nt, Timing& timing, const std::vector<double>& done,
                                  const std::vector<double>& busy,
                                  const std::vector<char>& measured_now) {
  if (timing.rate.size() != static_cast<std::size_t>(nt)) timing.rate.assign(nt, 0.0);
  for (int t = 0; t < nt; ++t)
    if (measured_now[t] && busy[t] > 0.0 && done[t] > 0.0) {
      const double rate = done[t] / busy[t];
      timing.rate[t] = timing.rate[t] > 0.0 ? 0.5 * (timing.rate[t] + rate) : rate;
    }
  double sum = 0.0;
  int measured = 0;
  for (const double r : timing.rate)
    if (r > 0.0) {
      sum += r;
      ++measured;
    }
  std::vector<double> weight(nt, 1.0);
  if (measured > 0) {
    const double mean = sum / measured;
    for (int t = 0; t < nt; ++t)
      weight[t] = std::max(timing.rate[t] > 0.0 ? timing.rate[t] : mean, 0.2 * mean);
  }
  return weight;
}

}  // namespace

// The threads' shares: contiguous ranges of rows (their pairs, and the
// intruder contacts of those disks: phases C + D, between the two
// barriers) and of disks (their gather and kick, and the next step's kick
// and drift: phases E and A, from the second barrier to the first). The two
// phases are balanced apart, since a thread waits at each barrier for the
// slowest. A row's work is its number of pairs; a disk's is its pairs (the
// gather reads each pair's force once at each end) plus kDiskWork for the
// kicks of a mobile disk. Ids follow the packer's spatial order, so a share
// is a band of the box and the two kinds of share of a thread nearly
// coincide: a thread reads and writes mostly its own disks, and only the
// pairs across a band's edge (and the intruder contacts there) move data
// between cores.
//
// The shares are weighted by how fast each thread did each kind of work
// since they were last set (busy time per work unit, as LAMMPS's `balance
// weight time`): the cores of a virtual machine are not equally fast, nor
// is one core from one second to the next, and the last thread also moves
// the intruders. With equal shares a step waits for the slowest thread.
// The first shares, before any thread is timed, are equal. Which thread
// does what changes no bit of any result (only the timing depends on the
// clock): each pair's force and each disk's sum are computed the same way
// by whichever thread.
void Simulation::Impl::compute_shares(int nt) {
  constexpr std::int64_t kDiskWork = 2;
  if (nt == 1 || near.row_start.size() != static_cast<std::size_t>(n) + 1) {
    share.assign(static_cast<std::size_t>(nt) + 1, n);
    share[0] = 0;
    disk_share = share;
    row_timing.work.assign(nt, 0);
    disk_timing.work.assign(nt, 0);
    return;
  }
  // A thread's rates are taken once it has been timed over kMinSteps
  // steps, which may span several cuts when the lists are built often.
  constexpr std::int64_t kMinSteps = 16;
  std::vector<double> busy_rows(nt, 0.0), busy_disks(nt, 0.0), done_rows(nt, 0.0),
      done_disks(nt, 0.0);
  std::vector<char> measured(nt, 0);
  for (int t = 0; t < nt && t < static_cast<int>(slots.size()); ++t) {
    ThreadSlot& sl = slots[t];
    if (sl.timed_steps < kMinSteps) continue;
    measured[t] = 1;
    busy_rows[t] = sl.busy_rows;
    busy_disks[t] = sl.busy_disks;
    done_rows[t] = sl.done_rows;
    done_disks[t] = sl.done_disks;
    sl.busy_rows = sl.busy_disks = sl.done_rows = sl.done_disks = 0.0;
    sl.timed_steps = 0;
  }
  const std::int32_t* rs = near.row_start.data();
  const std::int32_t* is = near.in_start.data();
  const std::int32_t* fs = far.row_start.data();
  cut_shares(
      n, nt, share_weights(nt, row_timing, done_rows, busy_rows, measured),
      [&](std::int32_t i) -> std::int64_t { return rs[i + 1] - rs[i] + fs[i + 1] - fs[i]; }, share,
      row_timing.work);
  cut_shares(
      n, nt, share_weights(nt, disk_timing, done_disks, busy_disks, measured),
      [&](std::int32_t i) -> std::int64_t {
        return rs[i + 1] - rs[i] + is[i + 1] - is[i] + (i < n_mobile ? kDiskWork : 0);
      },
      disk_share, disk_timing.work);
}

// Serial (called inside `omp single` or outside any team). Uses the grid
// binned at the last disk rebuild or re-bins it.
void Simulation::Impl::rebuild_intruders() {
  if (ni == 0) return;
  grid.bin(x.data(), y.data(), n);
  const DiskArrays d = arrays();
  for (int k = 0; k < ni; ++k) {
    IntruderContacts& c = ic[k];
    std::swap(c.cand, c.cand_old);
    std::swap(c.xi, c.xi_old);
    collect_candidates(grid, d, ix[k], iy[k], iradius[k], max_disk_radius, p.intruder_skin, c.cand);
    c.xi.assign(c.cand.size(), 0.0);
    std::size_t a = 0;
    for (std::size_t b = 0; b < c.cand.size() && a < c.cand_old.size(); ++b) {
      while (a < c.cand_old.size() && c.cand_old[a] < c.cand[b]) ++a;
      if (a < c.cand_old.size() && c.cand_old[a] == c.cand[b]) c.xi[b] = c.xi_old[a];
    }
    c.fx.assign(c.cand.size(), 0.0);
    c.fy.assign(c.cand.size(), 0.0);
    if (p.rotation) c.ft.assign(c.cand.size(), 0.0);
  }
  ixref = ix;
  disp_at_intruder_build = 0.0;
}

double Simulation::Impl::intruder_acceleration(int k) const {
  if (p.intruder_motion == IntruderMotion::RigidGroup) {
    double f = 0.0, m = 0.0;
    for (int q = 0; q < ni; ++q) {
      f += ifx[q] + drag;
      m += imass[q];
    }
    return f / m;
  }
  return (ifx[k] + drag) / imass[k];
}

void Simulation::Impl::kick_drift(std::int32_t i0, std::int32_t i1, ThreadSlot& slot,
                                  bool predicted) {
  const std::int32_t i_end = std::min<std::int32_t>(i1, static_cast<std::int32_t>(n_mobile));
  std::int64_t maxbits = 0;
  int bad = 0;
  auto run = [&](auto pred) {
    dispatch_kick(p.bottom_friction, has_external, [&](auto law, auto ext) {
      const auto [a, b] = split_lanes(i0, i_end, [&](auto v, std::int32_t j0, std::int32_t j1) {
        return kick_drift_loop<decltype(law)::value, decltype(ext)::value, decltype(pred)::value,
                               decltype(v)>(
            j0, j1, fx.data(), fy.data(), ext_fx.data(), ext_fy.data(), inv_mass.data(), vx.data(),
            vy.data(), vhx.data(), vhy.data(), vpx.data(), vpy.data(), x.data(), y.data(),
            xref.data(), yref.data(), hdt, dt, mu_g, lx, half_lx, scene.walls, half_ly, bad);
      });
      maxbits = std::max(a, b);
    });
  };
  if (predicted)
    run(std::true_type{});
  else
    run(std::false_type{});
  slot.drift_flag = bad;
  if (p.rotation && !predicted) {
    for (std::int32_t i = i0; i < i_end; ++i) {
      const double a = torque[i] * inv_inertia[i];
      omh[i] = omega[i] + hdt * a;
      omp[i] = omh[i] + hdt * a;
    }
  }
  slot.max_disp2 = std::bit_cast<double>(maxbits);
}

void Simulation::Impl::intruder_kick_drift(double& idisp) {
  idisp = 0.0;
  for (int k = 0; k < ni; ++k) {
    const double a = intruder_acceleration(k);
    ivh[k] = ivx[k] + hdt * a;
    ivp[k] = ivh[k] + hdt * a;
    double xn = ix[k] + dt * ivh[k];
    if (xn >= half_lx) {
      xn -= lx;
      ++iimage[k];
    } else if (xn < -half_lx) {
      xn += lx;
      --iimage[k];
    }
    ix[k] = xn;
    if (!ixref.empty())
      idisp = std::max(idisp, std::fabs(minimum_image(xn - ixref[k], lx, half_lx)));
  }
}

// Pair kinematics shared by the disk-disk and intruder-disk loops: the
// minimum-image separation (dx, dy) from j to i, the full-step velocity
// difference (dvx, dvy), the half-step one (dhx, dhy) and, with rotation,
// the spin terms r_i w_i + r_j w_j at the full and half step.
// V is double, or Lane2 for two pairs at once (dem/lanes.h).
template <class V = double>
struct PairInput {
  V dx, dy, rc, dvx, dvy, dhx, dhy, spin_full, spin_half;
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
// i and j; ri and rj receive the radii.
template <bool kRot, class V, class AtI, class AtJ>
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
  return in;
}

// One flat loop over the pairs q0..q1 of the half list: i and j are both
// read through index arrays, so the body is the same for every pair and has
// no branch; an x86-64-v3 build vectorises it with gathers (each lane is one
// pair, so the arithmetic per pair is unchanged and no sum is reordered). A
// free function of restrict-qualified arrays, so the compiler knows the
// outputs alias nothing it reads. Returns 1 when an overlap exceeds its limit.
template <bool kRot>
int disk_pair_loop(std::int32_t q0, std::int32_t q1, const std::int32_t* __restrict own,
                   const std::int32_t* __restrict nb, const double* __restrict X,
                   const double* __restrict Y, const double* __restrict R,
                   const double* __restrict VPX, const double* __restrict VPY,
                   const double* __restrict VHX, const double* __restrict VHY,
                   const double* __restrict OMP, const double* __restrict OMH,
                   double* __restrict pxi, double* __restrict ofx, double* __restrict ofy,
                   double* __restrict oft, const LinearSpringDashpot lw, const double box,
                   const double half_box, const double h, const double limit) {
  int flag = 0;
  std::int32_t q = q0;
  if constexpr (!kVectorisedLoops) {
    // Portable build: two pairs per iteration on Lane2, operands loaded lane
    // by lane; the last odd pair falls to the one-pair loop below.
    for (; q + 1 < q1; q += 2) {
      const std::int32_t i0 = own[q], i1 = own[q + 1], j0 = nb[q], j1 = nb[q + 1];
      Lane2 ri, rj;
      const PairInput<Lane2> in = disk_pair_input<kRot>(
          [&](const double* a) {
            return Lane2{a[i0], a[i1]};
          },
          [&](const double* a) {
            return Lane2{a[j0], a[j1]};
          },
          X, Y, R, VPX, VPY, VHX, VHY, OMP, OMH, box, half_box, ri, rj);
      Lane2 xi = {pxi[q], pxi[q + 1]};
      PairOutput<Lane2> o;
      evaluate_pair(lw, in, h, xi, o);
      pxi[q] = xi[0];
      pxi[q + 1] = xi[1];
      ofx[q] = o.fx[0];
      ofx[q + 1] = o.fx[1];
      ofy[q] = o.fy[0];
      ofy[q + 1] = o.fy[1];
      if constexpr (kRot) {
        oft[q] = o.ft[0];
        oft[q + 1] = o.ft[1];
      }
      flag |= any_lane(o.overlap > limit * select(ri < rj, ri, rj));
    }
  }
  for (; q < q1; ++q) {
    const std::int32_t i = own[q], j = nb[q];
    double ri, rj;
    const PairInput<double> in = disk_pair_input<kRot>(
        [&](const double* a) { return a[i]; }, [&](const double* a) { return a[j]; }, X, Y, R, VPX,
        VPY, VHX, VHY, OMP, OMH, box, half_box, ri, rj);
    if constexpr (!kVectorisedLoops) {
      // One pair at a time: an open pair is zero force and a zero spring,
      // without the square root and division (the values evaluate_pair
      // selects).
      if (in.dx * in.dx + in.dy * in.dy >= in.rc * in.rc) {
        pxi[q] = 0.0;
        ofx[q] = 0.0;
        ofy[q] = 0.0;
        if constexpr (kRot) oft[q] = 0.0;
        continue;
      }
    }
    PairOutput o;
    evaluate_pair(lw, in, h, pxi[q], o);
    ofx[q] = o.fx;
    ofy[q] = o.fy;
    if constexpr (kRot) oft[q] = o.ft;
    flag |= o.overlap > limit * select(ri < rj, ri, rj);
  }
  return flag;
}

// The gathered pair forces of disks [i0, i1): per disk the sums of -fx,
// -fy, +ft over its partner pairs (ascending owner), then of +fx, +fy, +ft
// over its own row, in that order: the sum order does not depend on who
// computes it. Two forms with the same bits:
// * gather_loops runs over the list, two loops per disk. Their exits vary
//   from disk to disk; the branch predictor learns the sequence of a few
//   thousand disks from step to step (the list changes only at a draw), but
//   not that of more, and then mispredicts at nearly every disk: about 10 ns
//   more per disk beyond a share of about 12000 disks (docs/performance.md,
//   "The gather of a large system").
// * gather_padded reads the kGatherWidth slots of GatherSlots, with no
//   branch but the rare one for a disk with more pairs. The (fx, fy) of a
//   pair enter as one two-lane add, negated by the sign mask for a partner
//   pair (a - b is a + (-b) exactly); the padding adds +0.0, which changes no
//   sum (a sum that starts at +0.0 is never -0.0). It reads more than the
//   loops do, and is slower than they are while the predictor holds the
//   sequence.
// The gathered pair forces of disk i over the pairs of `list`, in the
// gather's order: its partner pairs (ascending owner), negated, then its own
// row. slot(q) is the pair-force slot of list pair q. The one sum both
// gathers over lists run, so their orders cannot differ.
template <bool kRot, class Slot>
[[gnu::always_inline]] inline void gather_disk(std::int32_t i, const HalfList& list, Slot slot,
                                               const double* __restrict PFX,
                                               const double* __restrict PFY,
                                               const double* __restrict PFT, double* __restrict fx,
                                               double* __restrict fy, double* __restrict st) {
  const std::int32_t* rs = list.row_start.data();
  const std::int32_t* is = list.in_start.data();
  const std::int32_t* ip = list.in_pair.data();
  double sx = 0.0, sy = 0.0, t = 0.0;
  for (std::int32_t q = is[i]; q < is[i + 1]; ++q) {
    const std::int32_t e = slot(ip[q]);
    sx -= PFX[e];
    sy -= PFY[e];
    if constexpr (kRot) t += PFT[e];
  }
  for (std::int32_t q = rs[i]; q < rs[i + 1]; ++q) {
    const std::int32_t e = slot(q);
    sx += PFX[e];
    sy += PFY[e];
    if constexpr (kRot) t += PFT[e];
  }
  fx[i] = sx;
  fy[i] = sy;
  if constexpr (kRot) st[i] = t;
}

template <bool kRot>
void gather_loops(std::int32_t i0, std::int32_t i1, const HalfList& list,
                  const double* __restrict PFX, const double* __restrict PFY,
                  const double* __restrict PFT, double* __restrict fx, double* __restrict fy,
                  double* __restrict st) {
  for (std::int32_t i = i0; i < i1; ++i)
    gather_disk<kRot>(
        i, list, [](std::int32_t q) { return q; }, PFX, PFY, PFT, fx, fy, st);
}

template <bool kRot>
void gather_padded(std::int32_t i0, std::int32_t i1, const HalfList& list, const GatherSlots& slots,
                   const double* __restrict PFX, const double* __restrict PFY,
                   const double* __restrict PFT, double* __restrict fx, double* __restrict fy,
                   double* __restrict st) {
  const std::int32_t* __restrict const slot = slots.pair.data();
  const std::uint8_t* __restrict const partner = slots.partner.data();
  const std::uint8_t* __restrict const total = slots.total.data();
  for (std::int32_t i = i0; i < i1; ++i) {
    const std::int32_t* const mine = slot + static_cast<std::size_t>(i) * kGatherWidth;
    const Mask2* const sign = kPartnerSign.mask[partner[i]];
    Lane2 sxy = {0.0, 0.0};
    double t = 0.0;
#pragma GCC unroll 8
    for (int k = 0; k < kGatherWidth; ++k) {
      const std::int32_t pp = mine[k];
      const Lane2 f = {PFX[pp], PFY[pp]};
      sxy += reinterpret_cast<Lane2>(reinterpret_cast<Mask2>(f) ^ sign[k]);
      if constexpr (kRot) t += PFT[pp];
    }
    if (total[i] > kGatherWidth) [[unlikely]] {
      // The rest in the same order, from the list.
      const std::int32_t a = list.in_start[i], a_end = list.in_start[i + 1];
      for (std::int32_t q = a + kGatherWidth; q < a_end; ++q) {
        const std::int32_t pp = list.in_pair[q];
        sxy -= Lane2{PFX[pp], PFY[pp]};
        if constexpr (kRot) t += PFT[pp];
      }
      const std::int32_t skip = std::max<std::int32_t>(0, kGatherWidth - (a_end - a));
      for (std::int32_t pp = list.row_start[i] + skip; pp < list.row_start[i + 1]; ++pp) {
        sxy += Lane2{PFX[pp], PFY[pp]};
        if constexpr (kRot) t += PFT[pp];
      }
    }
    fx[i] = sxy[0];
    fy[i] = sxy[1];
    if constexpr (kRot) st[i] = t;
  }
}

// Whether disks i and j touch: the test of evaluate_pair, on the same
// operands in the same order.
[[gnu::always_inline]] inline bool disks_touch(std::int32_t i, std::int32_t j,
                                               const double* __restrict X,
                                               const double* __restrict Y,
                                               const double* __restrict R, const double box,
                                               const double half_box) {
  const double dx = minimum_image(X[i] - X[j], box, half_box), dy = Y[i] - Y[j];
  const double rc = R[i] + R[j];
  return dx * dx + dy * dy < rc * rc;
}

// hit[k] for the far pairs of slots [k0, k1): 1 where the pair touches or
// touched at the last test (live), else 0; returns whether any is 1
// (nearly never). A flat pass over three operands per disk and no branch
// (the x86-64-v3 build vectorises it).
std::int32_t test_far_pairs(std::int32_t k0, std::int32_t k1, const std::int32_t* __restrict own,
                            const std::int32_t* __restrict nb, const std::int32_t* __restrict live,
                            std::int32_t* __restrict hit, const double* __restrict X,
                            const double* __restrict Y, const double* __restrict R,
                            const double box, const double half_box) {
  std::int32_t any = 0;
  for (std::int32_t k = k0; k < k1; ++k) {
    const std::int32_t h =
        static_cast<std::int32_t>(disks_touch(own[k], nb[k], X, Y, R, box, half_box)) | live[k];
    hit[k] = h;
    any |= h;
  }
  return any;
}

// The pairs of rows [i0, i1), the disks of the calling thread's share: the
// near list's over the flat pair loop, then the far block's. Each pair's
// result does not depend on who computes it.
template <bool kRot>
void Simulation::Impl::pair_forces(std::int32_t i0, std::int32_t i1, ThreadSlot& slot) {
  const std::int32_t q0 = near.row_start[i0], q1 = near.row_start[i1];
  slot.overlap_flag = disk_pair_loop<kRot>(
      q0, q1, near.owner.data(), near.nbr.data(), x.data(), y.data(), radius.data(), vpx.data(),
      vpy.data(), vhx.data(), vhy.data(), kRot ? omp.data() : nullptr, kRot ? omh.data() : nullptr,
      near_xi.data(), pfx.data(), pfy.data(), kRot ? pft.data() : nullptr, law, lx, half_lx, dt,
      overlap_limit);
  slot.overlap_flag |= far_pair_forces<kRot>(far.row_start[i0], far.row_start[i1], slot);
}

// The far pairs of slots [k0, k1). Open at the draw, nearly all stay open
// until the next one, with zero spring and forces (as the pair loop would
// leave them): a pass tests them all, and only where one touches, or
// touched at the last test, are they evaluated one by one by the pair loop
// itself (the same arithmetic: an open pair's spring and forces become
// zero). The touching ones are noted for the gather (gather_all_pairs).
template <bool kRot>
int Simulation::Impl::far_pair_forces(std::int32_t k0, std::int32_t k1, ThreadSlot& slot) {
  slot.far_touching.clear();
  if (k0 >= k1 || !test_far_pairs(k0, k1, far.owner.data(), far.nbr.data(), far_live.data(),
                                  far_hit.data(), x.data(), y.data(), radius.data(), lx, half_lx))
    return 0;
  int flag = 0;
  for (std::int32_t k = k0; k < k1; ++k) {
    // Four flags at a time: nearly all are 0.
    if (k + 4 <= k1) {
      std::uint64_t four[2];
      std::memcpy(four, &far_hit[k], sizeof four);
      if ((four[0] | four[1]) == 0) {
        k += 3;
        continue;
      }
    }
    if (!far_hit[k]) continue;
    const bool touching =
        disks_touch(far.owner[k], far.nbr[k], x.data(), y.data(), radius.data(), lx, half_lx);
    flag |= disk_pair_loop<kRot>(k, k + 1, far.owner.data(), far.nbr.data(), x.data(), y.data(),
                                 radius.data(), vpx.data(), vpy.data(), vhx.data(), vhy.data(),
                                 kRot ? omp.data() : nullptr, kRot ? omh.data() : nullptr,
                                 far_xi.data(), pfx.data() + near_pairs, pfy.data() + near_pairs,
                                 kRot ? pft.data() + near_pairs : nullptr, law, lx, half_lx, dt,
                                 overlap_limit);
    far_live[k] = touching ? 1 : 0;
    if (touching) slot.far_touching.push_back(k);
  }
  slot.far_contacts += static_cast<std::int64_t>(slot.far_touching.size());
  return flag;
}

// The gathered pair forces of disk i over every pair of the contact list,
// near and far, in the gather's order: for a disk with a touching far
// pair, whose sum the near list's gather lacks (every other far pair adds
// +0.0, which changes no sum).
template <bool kRot>
void Simulation::Impl::gather_all_pairs(std::int32_t i) {
  const std::int32_t* slot = cand_slot.data();
  gather_disk<kRot>(
      i, cand_list, [slot](std::int32_t q) { return slot[q]; }, pfx.data(), pfy.data(),
      kRot ? pft.data() : nullptr, fx.data(), fy.data(), kRot ? spin_sum.data() : nullptr);
}

// The intruder contacts of the disks [i0, i1) (a thread's share: the
// candidates are sorted by id, so that is a contiguous range of each list).
// Intruder k is "i" of each pair (n points from the disk to the intruder
// centre); the disk receives the negative force, accumulated over the
// intruders in the order k = 0, 1, ... as when one thread does all.
template <bool kRot>
int Simulation::Impl::intruder_contacts(std::int32_t i0, std::int32_t i1) {
  int overlap_flag = 0;
  for (int k = 0; k < ni; ++k) {
    IntruderContacts& c = ic[k];
    const double R = iradius[k];
    const auto q0 = static_cast<std::size_t>(std::lower_bound(c.cand.begin(), c.cand.end(), i0) -
                                             c.cand.begin());
    const auto q1 = static_cast<std::size_t>(std::lower_bound(c.cand.begin(), c.cand.end(), i1) -
                                             c.cand.begin());
    for (std::size_t q = q0; q < q1; ++q) {
      const std::int32_t j = c.cand[q];
      PairInput in;
      in.dx = minimum_image(ix[k] - x[j], lx, half_lx);
      in.dy = iy[k] - y[j];
      in.rc = R + radius[j];
      in.dvx = ivp[k] - vpx[j];
      in.dvy = -vpy[j];
      in.dhx = ivh[k] - vhx[j];
      in.dhy = -vhy[j];
      if constexpr (kRot) {
        in.spin_full = radius[j] * omp[j];
        in.spin_half = radius[j] * omh[j];
      } else {
        in.spin_full = 0.0;
        in.spin_half = 0.0;
      }
      PairOutput o;
      if (evaluate_pair(law, in, dt, c.xi[q], o)) {
        c.fx[q] = o.fx;
        c.fy[q] = o.fy;
        if constexpr (kRot) c.ft[q] = o.ft;
        if (o.overlap > overlap_limit * radius[j]) overlap_flag = 1;
      } else {
        c.fx[q] = 0.0;
        c.fy[q] = 0.0;
        if constexpr (kRot) c.ft[q] = 0.0;
      }
      from_intruder_fx[j] -= c.fx[q];
      from_intruder_fy[j] -= c.fy[q];
      if constexpr (kRot) from_intruder_ft[j] += c.ft[q];
    }
  }
  return overlap_flag;
}

// Contact force on each intruder: the sum over its candidates in list
// order. Serial, after every share's intruder_contacts.
void Simulation::Impl::intruder_totals() {
  for (int k = 0; k < ni; ++k) {
    const IntruderContacts& c = ic[k];
    double sx = 0.0, sy = 0.0;
    for (std::size_t q = 0; q < c.cand.size(); ++q) {
      sx += c.fx[q];
      sy += c.fy[q];
    }
    ifx[k] = sx;
    ify[k] = sy;
  }
}

template <bool kRot>
void Simulation::Impl::gather_kick(std::int32_t i0, std::int32_t i1, ThreadSlot& slot,
                                   const ThreadSlot* team, int team_size, bool ahead) {
  const double* PFX = pfx.data();
  const double* PFY = pfy.data();
  const double* PFT = kRot ? pft.data() : nullptr;
  double* ST = kRot ? spin_sum.data() : nullptr;
  // Gather: per disk, in ascending partner id (pairs where it is j, then
  // its own row), then the intruder contacts. Wall disks too (their forces
  // are reported).
  if (padded_gather)
    gather_padded<kRot>(i0, i1, near, gather_slots, PFX, PFY, PFT, fx.data(), fy.data(), ST);
  else
    gather_loops<kRot>(i0, i1, near, PFX, PFY, PFT, fx.data(), fy.data(), ST);
  // The disks of touching far pairs again, over all their pairs.
  for (int t = 0; t < team_size; ++t)
    for (const std::int32_t k : team[t].far_touching)
      for (const std::int32_t d : {far.owner[k], far.nbr[k]})
        if (d >= i0 && d < i1) gather_all_pairs<kRot>(d);
  // Then the intruder contacts, at the candidates only: elsewhere the sum
  // they add is +0.0, and adding +0.0 changes no sum (a gathered sum starts
  // at +0.0 and so is never -0.0). A disk listed by two intruders takes its
  // total at the first and +0.0 at the second.
  for (int k = 0; k < ni; ++k) {
    const std::vector<std::int32_t>& cand = ic[k].cand;
    for (auto it = std::lower_bound(cand.begin(), cand.end(), i0); it != cand.end() && *it < i1;
         ++it) {
      const std::int32_t j = *it;
      fx[j] += from_intruder_fx[j];
      fy[j] += from_intruder_fy[j];
      from_intruder_fx[j] = 0.0;
      from_intruder_fy[j] = 0.0;
      if constexpr (kRot) {
        ST[j] += from_intruder_ft[j];
        from_intruder_ft[j] = 0.0;
      }
    }
  }
  // Kick the mobile disks among them.
  const std::int32_t i_end = std::min<std::int32_t>(i1, static_cast<std::int32_t>(n_mobile));
  int bad = 0;
  auto run = [&](auto ah) {
    dispatch_kick(p.bottom_friction, has_external, [&](auto law, auto ext) {
      const auto [a, b] =
          split_wide_lanes(i0, i_end, [&](auto v, std::int32_t j0, std::int32_t j1) {
            return kick_loop<decltype(law)::value, decltype(ext)::value, kRot, decltype(ah)::value,
                             decltype(v)>(
                j0, j1, fx.data(), fy.data(), ST, ext_fx.data(), ext_fy.data(), inv_mass.data(),
                vhx.data(), vhy.data(), vpx.data(), vpy.data(), vx.data(), vy.data(), radius.data(),
                kRot ? omh.data() : nullptr, kRot ? omp.data() : nullptr,
                kRot ? inv_inertia.data() : nullptr, kRot ? torque.data() : nullptr,
                kRot ? omega.data() : nullptr, hdt, mu_g);
          });
      bad = a | b;
    });
  };
  if (ahead)
    run(std::true_type{});
  else
    run(std::false_type{});
  slot.bad_flag = bad;
}

void Simulation::Impl::intruder_kick() {
  for (int k = 0; k < ni; ++k) ivx[k] = ivh[k] + hdt * intruder_acceleration(k);
  for (int k = 0; k < ni; ++k) {
    ifx_sum[k] += ifx[k];
    ify_sum[k] += ify[k];
  }
  ++isum_steps;
}

void Simulation::Impl::advance(std::int64_t steps) {
  if (steps <= 0) return;
  if (p.rotation)
    advance_impl<true>(steps);
  else
    advance_impl<false>(steps);
}

// Two barriers per step. The end of a step needs none: the next kick +
// drift of a thread reads only its own disks, which its own gather and kick
// just wrote (and the last thread moves the intruders in both), and every read of
// another thread's data comes after the next barrier. The watchdog flags
// are read after the barrier that follows their writing: the drift's and
// the previous step's kick's after the first, the pair forces' after the
// second, the last step's kick's after the parallel region.
template <bool kRot>
void Simulation::Impl::advance_impl(std::int64_t steps) {
  std::int64_t error_step = -1;  // the step to report, when the watchdog trips
  if (static_cast<int>(slots.size()) < threads) slots.assign(threads, ThreadSlot{});
  for (ThreadSlot& sl : slots) sl.overlap_flag = sl.drift_flag = sl.bad_flag = 0;
  double idisp_shared = 0.0;
#pragma omp parallel num_threads(threads)
  {
    const int nt = omp_get_num_threads();
    const int tid = omp_get_thread_num();
    // The shares of the last call stand while the team is the same (they
    // are recut at each list build): the threads' timing then goes on
    // across calls, which the samplers make every few steps.
#pragma omp single
    {
      if (share.size() != static_cast<std::size_t>(nt) + 1 || share.back() != n) compute_shares(nt);
      step_barrier.reset(nt);
    }
    std::int32_t i0 = share[tid], i1 = share[tid + 1];            // rows
    std::int32_t d0 = disk_share[tid], d1 = disk_share[tid + 1];  // disks
    ThreadSlot& slot = slots[tid];
    // Each thread's busy time for compute_shares (steady_clock, two
    // readings per phase; not needed with one thread).
    const bool timed = nt > 1;
    const auto since = [](std::chrono::steady_clock::time_point t0) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    for (std::int64_t s = 0; s < steps; ++s) {
      // A: kick + drift.
      auto t_phase =
          timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
      kick_drift(d0, d1, slot, s > 0);
      if (tid == nt - 1) intruder_kick_drift(idisp_shared);
      if (timed) slot.busy_disks += since(t_phase);
      step_barrier.wait();
      // Watchdog: the previous step's second kick (`step` counts that step),
      // then this step's drift (step + 1 is the step being taken).
      int kick_flags = 0, drift_flags = 0;
      for (int t = 0; t < nt; ++t) {
        kick_flags |= slots[t].bad_flag;
        drift_flags |= slots[t].drift_flag;
      }
      if (ni > 0) {
        kick_flags |= !std::isfinite(ivx[0]);
        drift_flags |= !std::isfinite(ix[0]);
      }
      if (kick_flags || drift_flags) {
        if (tid == 0) error_step = kick_flags ? step : step + 1;
        break;
      }
      // B: list decisions (every thread computes the same ones). dmax is
      // the largest displacement since the contact list was drawn. Once a
      // disk may have moved half the contact skin, the list is drawn again,
      // from the candidate list if that still holds every pair within the
      // contact skin of touching (each disk moved less than half of
      // neighbor_skin - contact_skin since its build), else after a build.
      double maxd2 = 0.0;
      for (int t = 0; t < nt; ++t) maxd2 = std::max(maxd2, slots[t].max_disp2);
      const double dmax = std::sqrt(maxd2);
      const bool draw = 2.0 * dmax > contact_skin_now || !std::isfinite(dmax);
      const bool intruders_due =
          ni > 0 && idisp_shared + dmax + disp_at_intruder_build > p.intruder_skin;
      bool built = false;
      if (draw) {
#pragma omp single
        cand_disp = candidate_displacement();
        built = !std::isfinite(dmax) || !(2.0 * cand_disp <= p.neighbor_skin - contact_skin_now);
        if (built)
          rebuild_disks();  // also new shares (collective, ends in a barrier)
        else
          draw_contacts(false, dmax);  // collective
        i0 = share[tid];
        i1 = share[tid + 1];
        d0 = disk_share[tid];
        d1 = disk_share[tid + 1];
      }
      if (intruders_due || (ni > 0 && built)) {
#pragma omp single
        {
          const double keep = draw ? 0.0 : dmax;
          rebuild_intruders();
          disp_at_intruder_build = keep;
        }
      }
      // C + D: the pair forces and the intruder contacts of the thread's
      // share of rows.
      if (timed) t_phase = std::chrono::steady_clock::now();
      pair_forces<kRot>(i0, i1, slot);
      slot.overlap_flag |= intruder_contacts<kRot>(i0, i1);
      if (timed) slot.busy_rows += since(t_phase);
      step_barrier.wait();
      int overlap_flags = 0;
      for (int t = 0; t < nt; ++t) overlap_flags |= slots[t].overlap_flag;
      if (overlap_flags) {
        if (tid == 0) error_step = step + 1;
        break;
      }
      // E: gather + kick.
      if (timed) t_phase = std::chrono::steady_clock::now();
      gather_kick<kRot>(d0, d1, slot, slots.data(), nt, s + 1 < steps);
      if (tid == nt - 1) {
        intruder_totals();
        intruder_kick();
        ++step;
        time += dt;
      }
      if (timed) {
        slot.busy_disks += since(t_phase);
        slot.done_rows += static_cast<double>(row_timing.work[tid]);
        slot.done_disks += static_cast<double>(disk_timing.work[tid]);
        ++slot.timed_steps;
      }
    }
  }
  if (error_step < 0) {
    int kick_flags = 0;
    for (const ThreadSlot& sl : slots) kick_flags |= sl.bad_flag;
    if (ni > 0) kick_flags |= !std::isfinite(ivx[0]);
    if (kick_flags) error_step = step;
  }
  if (error_step >= 0) diagnose(error_step);
}

void Simulation::Impl::diagnose(std::int64_t at_step) const {
  // First particle (lowest id) with a problem, in a fixed order of causes.
  for (std::int32_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(vx[i]) ||
        !std::isfinite(vy[i]) || !std::isfinite(vhx[i]) || !std::isfinite(vhy[i]) ||
        !std::isfinite(fx[i]) || !std::isfinite(fy[i]))
      throw InstabilityError(at_step, i, "non-finite position, velocity or force (NaN/inf)");
  }
  for (int k = 0; k < ni; ++k)
    if (!std::isfinite(ix[k]) || !std::isfinite(ivx[k]) || !std::isfinite(ifx[k]))
      throw InstabilityError(at_step, n + k,
                             "non-finite intruder position, velocity or force (NaN/inf)");
  if (scene.walls)
    for (std::int32_t i = 0; i < n_mobile; ++i)
      if (std::fabs(y[i]) > half_ly)
        throw InstabilityError(
            at_step, i,
            "mobile disk crossed the wall line y = " + num(y[i] > 0 ? half_ly : -half_ly) +
                " (y = " + num(y[i]) + " d)");
  for (std::int32_t i = 0; i < n; ++i) {
    for (std::int32_t q = cand_list.row_start[i]; q < cand_list.row_start[i + 1]; ++q) {
      const std::int32_t j = cand_list.nbr[q];
      const double dx = minimum_image(x[i] - x[j], lx, half_lx), dy = y[i] - y[j];
      const double ov = radius[i] + radius[j] - std::sqrt(dx * dx + dy * dy);
      const double dmin = 2.0 * std::min(radius[i], radius[j]);
      if (ov > p.max_overlap_fraction * dmin)
        throw InstabilityError(at_step, i,
                               "overlap " + num(ov) + " d with particle " + std::to_string(j) +
                                   " exceeds " + num(p.max_overlap_fraction) +
                                   " of the smaller diameter " + num(dmin) + " d");
    }
  }
  for (int k = 0; k < ni; ++k) {
    for (const std::int32_t j : ic[k].cand) {
      const double dx = minimum_image(ix[k] - x[j], lx, half_lx), dy = iy[k] - y[j];
      const double ov = iradius[k] + radius[j] - std::sqrt(dx * dx + dy * dy);
      if (ov > p.max_overlap_fraction * 2.0 * radius[j])
        throw InstabilityError(at_step, j,
                               "overlap " + num(ov) + " d with intruder " + std::to_string(n + k) +
                                   " exceeds " + num(p.max_overlap_fraction) +
                                   " of the disk diameter " + num(2.0 * radius[j]) + " d");
    }
  }
  throw InstabilityError(at_step, -1, "watchdog tripped without a located cause");
}

void Simulation::Impl::initial_forces() {
  // Forces at the current state without advancing the springs: the
  // half-step velocities are zero (dxi = 0) and the full-step ones are v.
  vpx = vx;
  vpy = vy;
  std::fill(vhx.begin(), vhx.end(), 0.0);
  std::fill(vhy.begin(), vhy.end(), 0.0);
  for (int k = 0; k < ni; ++k) {
    ivp[k] = ivx[k];
    ivh[k] = 0.0;
  }
  if (p.rotation) {
    omp = omega;
    std::fill(omh.begin(), omh.end(), 0.0);
  }
  ThreadSlot slot;
  int flag = 0;
  auto body = [&](auto rot) {
    constexpr bool kRot = decltype(rot)::value;
    pair_forces<kRot>(0, n, slot);
    flag = intruder_contacts<kRot>(0, n);
    intruder_totals();
    // Gather without kicking: reuse gather_kick on a copy of the velocities.
    std::vector<double> keep_vx = vx, keep_vy = vy, keep_om = omega;
    gather_kick<kRot>(0, n, slot, &slot, 1, false);
    vx = keep_vx;
    vy = keep_vy;
    if constexpr (kRot) omega = keep_om;
  };
  if (p.rotation)
    body(std::true_type{});
  else
    body(std::false_type{});
}

// ------------------------------------------------------------------ public

Simulation::Simulation(const Scene& scene, const DynamicsParams& params, const State& state)
    : impl_(std::make_unique<Impl>(scene, params, state)) {}

Simulation::~Simulation() = default;

void Simulation::run(std::int64_t steps, const Progress& progress) {
  if (steps < 0) throw std::invalid_argument("dem: run() with a negative step count");
  const std::int64_t chunk = progress ? std::max<std::int64_t>(1, steps / 100) : steps;
  std::int64_t done = 0;
  while (done < steps) {
    const std::int64_t k = std::min(chunk, steps - done);
    impl_->advance(k);
    done += k;
    if (progress) progress(done, steps);
  }
}

void Simulation::run_sampled(std::int64_t steps, std::int64_t every,
                             const std::function<void(Simulation&)>& on_sample,
                             const Progress& progress) {
  if (every <= 0)
    throw std::invalid_argument("dem: sampling interval must be a positive step count");
  std::int64_t done = 0;
  while (done < steps) {
    const std::int64_t k = std::min(every, steps - done);
    impl_->advance(k);
    done += k;
    if (k == every && on_sample) on_sample(*this);
    if (progress) progress(done, steps);
  }
}

void Simulation::set_drag_force(double f) {
  if (!std::isfinite(f)) throw std::invalid_argument("dem: drag force must be finite");
  impl_->drag = f;
}
double Simulation::drag_force() const {
  return impl_->drag;
}

void Simulation::set_external_force(std::int64_t id, double fx, double fy) {
  Impl& m = *impl_;
  if (id < 0 || id >= m.n_mobile)
    throw std::invalid_argument("dem: external force on a particle that is not a mobile disk");
  if (!m.has_external) {
    m.ext_fx.assign(m.n, 0.0);
    m.ext_fy.assign(m.n, 0.0);
    m.has_external = true;
  }
  m.ext_fx[id] = fx;
  m.ext_fy[id] = fy;
}

void Simulation::stop_intruders() {
  for (auto& v : impl_->ivx) v = 0.0;
}

double Simulation::time() const {
  return impl_->time;
}
std::int64_t Simulation::step_count() const {
  return impl_->step;
}
double Simulation::dt() const {
  return impl_->dt;
}
int Simulation::n_intruders() const {
  return impl_->ni;
}
std::int64_t Simulation::n_mobile() const {
  return impl_->n_mobile;
}
double Simulation::intruder_x(int k) const {
  return impl_->ix.at(k) + static_cast<double>(impl_->iimage.at(k)) * impl_->lx;
}
double Simulation::intruder_vx(int k) const {
  return impl_->ivx.at(k);
}
double Simulation::intruder_fx(int k) const {
  return impl_->ifx.at(k);
}
double Simulation::intruder_fy(int k) const {
  return impl_->ify.at(k);
}
std::int64_t Simulation::neighbor_pairs() const {
  return static_cast<std::int64_t>(impl_->near_pairs) + impl_->far_pairs;
}

std::int64_t Simulation::candidate_pairs() const {
  return static_cast<std::int64_t>(impl_->cand_list.pairs());
}
std::int64_t Simulation::near_pairs() const {
  return impl_->near_pairs;
}

std::int64_t Simulation::far_pair_contacts() const {
  std::int64_t total = 0;
  for (const auto& sl : impl_->slots) total += sl.far_contacts;
  return total;
}

std::int64_t Simulation::contact_list_draws() const {
  return impl_->draws;
}

std::int64_t Simulation::neighbor_rebuilds() const {
  return impl_->rebuilds;
}

IntruderSample Simulation::sample_intruders() {
  Impl& m = *impl_;
  IntruderSample s;
  s.time = m.time;
  s.steps_averaged = m.isum_steps;
  for (int k = 0; k < m.ni; ++k) {
    s.x.push_back(intruder_x(k));
    s.vx.push_back(m.ivx[k]);
    s.fx.push_back(m.ifx[k]);
    s.fy.push_back(m.ify[k]);
    const double c = m.isum_steps > 0 ? 1.0 / static_cast<double>(m.isum_steps) : 0.0;
    s.fx_mean.push_back(m.isum_steps > 0 ? m.ifx_sum[k] * c : m.ifx[k]);
    s.fy_mean.push_back(m.isum_steps > 0 ? m.ify_sum[k] * c : m.ify[k]);
    m.ifx_sum[k] = 0.0;
    m.ify_sum[k] = 0.0;
  }
  m.isum_steps = 0;
  return s;
}

double Simulation::kinetic_energy() const {
  const Impl& m = *impl_;
  double e = 0.0;
  for (std::int32_t i = 0; i < m.n_mobile; ++i) {
    e += 0.5 * m.mass[i] * (m.vx[i] * m.vx[i] + m.vy[i] * m.vy[i]);
    if (m.p.rotation) e += 0.25 * m.mass[i] * m.radius[i] * m.radius[i] * m.omega[i] * m.omega[i];
  }
  for (int k = 0; k < m.ni; ++k) e += 0.5 * m.imass[k] * m.ivx[k] * m.ivx[k];
  return e;
}

double Simulation::max_overlap() const {
  double best = 0.0;
  for (const ContactRecord& c : contacts()) best = std::max(best, c.overlap);
  return best;
}

State Simulation::state() const {
  const Impl& m = *impl_;
  State s;
  s.lx = m.scene.lx;
  s.ly = m.scene.ly;
  s.time = m.time;
  s.step = m.step;
  s.forces_valid = true;
  s.x = m.x;
  s.y = m.y;
  s.vx = m.vx;
  s.vy = m.vy;
  s.fx = m.fx;
  s.fy = m.fy;
  s.radius = m.radius;
  s.mass = m.mass;
  s.species = m.species;
  s.kind.assign(m.n, static_cast<std::int32_t>(Kind::Mobile));
  for (std::int32_t i = static_cast<std::int32_t>(m.n_mobile); i < m.n; ++i)
    s.kind[i] = static_cast<std::int32_t>(Kind::Wall);
  if (m.p.rotation) {
    s.omega = m.omega;
    s.torque = m.torque;
  }
  for (int k = 0; k < m.ni; ++k) {
    s.x.push_back(m.ix[k]);
    s.y.push_back(m.iy[k]);
    s.vx.push_back(m.ivx[k]);
    s.vy.push_back(0.0);
    s.fx.push_back(m.ifx[k]);
    s.fy.push_back(m.ify[k]);
    s.radius.push_back(m.iradius[k]);
    s.mass.push_back(m.imass[k]);
    s.species.push_back(static_cast<std::int32_t>(Species::Intruder));
    s.kind.push_back(static_cast<std::int32_t>(Kind::Intruder));
    if (m.p.rotation) {
      s.omega.push_back(0.0);
      s.torque.push_back(0.0);
    }
  }
  s.intruder_image = m.iimage;
  for (std::int32_t i = 0; i < m.n; ++i)
    for (std::int32_t q = m.cand_list.row_start[i]; q < m.cand_list.row_start[i + 1]; ++q)
      if (m.spring(q) != 0.0) s.springs.push_back({i, m.cand_list.nbr[q], m.spring(q)});
  for (int k = 0; k < m.ni; ++k)
    for (std::size_t q = 0; q < m.ic[k].cand.size(); ++q)
      if (m.ic[k].xi[q] != 0.0) s.springs.push_back({m.ic[k].cand[q], m.n + k, m.ic[k].xi[q]});
  std::sort(s.springs.begin(), s.springs.end(),
            [](const TangentialSpring& a, const TangentialSpring& b) {
              return a.i != b.i ? a.i < b.i : a.j < b.j;
            });
  return s;
}

std::vector<ContactRecord> Simulation::contacts() const {
  const Impl& m = *impl_;
  std::vector<ContactRecord> out;
  auto fill = [&](ContactRecord& c, double dx, double dy, double rc, double cfx, double cfy,
                  double cxi) {
    const double r = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / r, ny = dy / r;
    c.branch_x = dx;
    c.branch_y = dy;
    c.fx = cfx;
    c.fy = cfy;
    c.fn = cfx * nx + cfy * ny;
    c.ft = cfx * -ny + cfy * nx;
    c.overlap = rc - r;
    c.xi = cxi;
    c.sliding = std::fabs(c.ft) >= m.law.mu * std::max(c.fn, 0.0) * (1.0 - 1e-9);
  };
  for (std::int32_t i = 0; i < m.n; ++i) {
    for (std::int32_t q = m.cand_list.row_start[i]; q < m.cand_list.row_start[i + 1]; ++q) {
      const std::int32_t e = m.cand_slot[q];
      if (e == m.near_pairs + m.far_pairs) continue;  // out of the contact list: open
      const std::int32_t j = m.cand_list.nbr[q];
      const double dx = minimum_image(m.x[i] - m.x[j], m.lx, m.half_lx), dy = m.y[i] - m.y[j];
      const double rc = m.radius[i] + m.radius[j];
      if (dx * dx + dy * dy >= rc * rc) continue;
      ContactRecord c;
      c.i = i;
      c.j = j;
      fill(c, dx, dy, rc, m.pfx[e], m.pfy[e], m.spring(q));
      out.push_back(c);
    }
  }
  for (int k = 0; k < m.ni; ++k) {
    const auto& ck = m.ic[k];
    for (std::size_t q = 0; q < ck.cand.size(); ++q) {
      const std::int32_t j = ck.cand[q];
      const double dx = minimum_image(m.ix[k] - m.x[j], m.lx, m.half_lx), dy = m.iy[k] - m.y[j];
      const double rc = m.iradius[k] + m.radius[j];
      if (dx * dx + dy * dy >= rc * rc) continue;
      ContactRecord c;
      c.i = m.n + k;
      c.j = j;
      fill(c, dx, dy, rc, ck.fx[q], ck.fy[q], ck.xi[q]);
      out.push_back(c);
    }
  }
  return out;
}

void Simulation::positions(std::vector<double>& px, std::vector<double>& py) const {
  const Impl& m = *impl_;
  px = m.x;
  py = m.y;
  for (int k = 0; k < m.ni; ++k) {
    px.push_back(m.ix[k]);
    py.push_back(m.iy[k]);
  }
}

}  // namespace granudrag::dem
