// Contact laws: one small struct per law, holding its parameters and one
// `evaluate` that turns the contact kinematics into a normal and a tangential
// force (HOOMD-blue pair-evaluator style). The pair loops of the simulation
// (disk-disk and intruder-disk) compute the kinematics and call `evaluate`;
// the engine is compiled once per law and picks one per run
// (dem/contact_laws.h), as it does for the bottom-friction law, so the pair
// loop holds no switch.
//
// What a law provides (LinearSpringDashpot below; HertzMindlinTsuji in
// contact_law_hertz.h):
//   kName, kLaw                its value of the config key contact.law and
//                              of ContactParams::law
//   kUsesEffectiveRadius       whether evaluate reads k.r_eff (the pair
//                              loops compute it only then)
//   from(ContactParams)        the law with a run's parameters
//   evaluate(kinematics, xi)   the force, advancing the tangential spring xi
//   normal_restitution(m_eff)  e_n of a head-on contact of effective mass
//                              m_eff, 1 (both laws here: independent of the
//                              impact speed and of r_eff)
//   tangential_restitution(m_eff)  the same for the tangential spring and
//                              dashpot alone (the e_t of the paper's Eq. 4), 1
//   collision_time(m_eff, r_eff, v)  duration of a head-on contact at impact
//                              speed v (d/t0), t0
//   stiffest(r_eff, max_overlap)  the largest tangent stiffnesses and
//                              dampings over overlaps up to max_overlap (d),
//                              for the stability bounds of the explicit
//                              scheme (dem/params.cpp)
//   shortest_collision_time(m_eff, r_eff, max_overlap)  the collision time
//                              the automatic step resolves, t0: the shortest
//                              a contact the watchdog lets through can have
//
// LinearSpringDashpot implements the paper's Eqs. (2) and (3):
//   F_n = k_n delta - eta_n v_n                                   (Eq. 2)
//   F_t = -k_t xi - eta_t v_t, capped at mu max(F_n, 0)           (Eq. 3)
// with the Cundall-Strack tangential spring xi, a scalar along the current
// tangent t (in 2D the tangent plane is a line, so storing xi along t rotates
// the spring with the contact for free). When the trial force exceeds the
// Coulomb cap the contact slides: F_t is set to the cap and xi is reset so
// that -k_t xi - eta_t v_t equals it (Luding 2008, Granul. Matter 10:235,
// eq. 20). The normal force is not clipped: F_n < 0 (dashpot attraction near
// separation) is kept, as Eq. (2) states, and then the friction cap is zero.
//
// Sign conventions (used by every caller): n = (r_i - r_j)/|r_i - r_j| points
// from j to i, t = (-n_y, n_x); the force on i is F_n n + F_t t, the force on
// j its negative. v_n = (v_i - v_j).n (negative when approaching), v_t the
// tangential relative velocity of the contact points. Under the exchange
// i <-> j both n and t flip, v_n, v_t and xi keep their values, so the pair
// force is exactly antisymmetric in floating point.
#pragma once

#include <cmath>

#include "dem/lanes.h"
#include "dem/params.h"
#include "dem/select.h"

namespace granudrag::dem {

// V is double, or Lane2 for two contacts at once (dem/lanes.h); the
// arithmetic of each lane is that of the double form.
template <class V>
struct BasicContactKinematics {
  V overlap;  // delta = r_i + r_j - |r_i - r_j| > 0, d
  V vn;       // normal relative velocity at the force-evaluation time, d/t0
  V vt;       // tangential relative velocity at the force-evaluation time, d/t0
  V dxi;      // tangential relative displacement of the contact points over the last step, d
  V r_eff;    // r_i r_j / (r_i + r_j), d; set only for a law with kUsesEffectiveRadius
};

template <class V>
struct BasicContactForce {
  V fn;                         // normal force on i along n, k_n d
  V ft;                         // tangential force on i along t, k_n d
  decltype(V{} > V{}) sliding;  // the Coulomb cap was met this step
};

using ContactKinematics = BasicContactKinematics<double>;
using ContactForce = BasicContactForce<double>;

// Tangent stiffnesses (force per overlap, k_n) and dampings (sqrt(m k_n)) of
// a law at some overlap: what the stability bounds of the explicit scheme
// are made of.
struct ContactStiffness {
  double kn = 0, kt = 0, eta_n = 0, eta_t = 0;
};

// The damped linear oscillator m_eff x'' = -k x - eta x' started at x = 0:
// the half period of its contact, and -x'(end)/x'(0). Over-damped
// (eta >= 2 sqrt(m_eff k)): the undamped half period and e = 0.
double linear_oscillator_contact_time(double k, double eta, double m_eff);
double linear_oscillator_restitution(double k, double eta, double m_eff);

struct LinearSpringDashpot {
  static constexpr const char* kName = "linear";
  static constexpr ContactLaw kLaw = ContactLaw::LinearSpringDashpot;
  static constexpr bool kUsesEffectiveRadius = false;

  double kn = 1.0;      // k_n
  double kt = 1.0;      // k_n
  double eta_n = 1.0;   // sqrt(m k_n)
  double eta_t = 1.0;   // sqrt(m k_n)
  double mu = 0.2;      // 1
  double inv_kt = 1.0;  // 1 / k_t (0 when k_t = 0), 1/k_n

  static LinearSpringDashpot from(const ContactParams& c) {
    return {c.kn, c.kt, c.eta_n, c.eta_t, c.mu, c.kt > 0.0 ? 1.0 / c.kt : 0.0};
  }

  // xi: the tangential spring of this contact (d), advanced by k.dxi and, on
  // sliding, reset to the Coulomb cap.
  template <class V>
  [[gnu::always_inline]] inline BasicContactForce<V> evaluate(const BasicContactKinematics<V>& k,
                                                              V& xi) const {
    BasicContactForce<V> f;
    f.fn = kn * k.overlap - eta_n * k.vn;
    const V xi_trial = xi + k.dxi;
    const V ft_trial = -kt * xi_trial - eta_t * k.vt;
    const V cap = mu * select(f.fn > 0.0, f.fn, V{});
    // Both outcomes are computed and one is selected by mask arithmetic, so
    // the sliding test is not a branch the predictor cannot learn.
    const V ft_cap = lane_copysign(cap, ft_trial);
    const V xi_cap = -(ft_cap + eta_t * k.vt) * inv_kt;
    f.sliding = lane_fabs(ft_trial) > cap;
    f.ft = select(f.sliding, ft_cap, ft_trial);
    xi = select(f.sliding, xi_cap, xi_trial);
    return f;
  }

  // e_n = exp(-gamma t_c), gamma = eta_n / (2 m_eff): exp(-pi) = 0.0432 for
  // the paper's small-small pair.
  double normal_restitution(double m_eff) const {
    return linear_oscillator_restitution(kn, eta_n, m_eff);
  }
  double tangential_restitution(double m_eff) const {
    return linear_oscillator_restitution(kt, eta_t, m_eff);
  }
  // t_c = pi / sqrt(k_n/m_eff - gamma^2), whatever the speed and radii.
  double collision_time(double m_eff, double /*r_eff*/, double /*v_impact*/) const {
    return linear_oscillator_contact_time(kn, eta_n, m_eff);
  }
  ContactStiffness stiffest(double /*r_eff*/, double /*max_overlap*/) const {
    return {kn, kt, eta_n, eta_t};
  }
  double shortest_collision_time(double m_eff, double r_eff, double max_overlap) const {
    (void)max_overlap;
    return collision_time(m_eff, r_eff, 0.0);
  }
};

}  // namespace granudrag::dem
