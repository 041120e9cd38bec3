// Hertz-Mindlin contact with Tsuji-type damping (Tsuji, Tanaka and Ishida
// 1992, Powder Technol. 71:239; the elastic part is that of LAMMPS's
// gran/hertz/history, whose stiffnesses are those of the linear law scaled
// by sqrt(r_eff delta)):
//   F_n = k_n sqrt(r_eff delta) delta - eta_n (r_eff delta)^(1/4) v_n
//   F_t = -k_t sqrt(r_eff delta) xi - eta_t (r_eff delta)^(1/4) v_t,
//         capped at mu max(F_n, 0)
// with r_eff = r_i r_j / (r_i + r_j), the same Cundall-Strack spring xi and
// the same slip reset as the linear law (contact_law.h, whose sign
// conventions hold here). The stiffness grows as the contact flattens,
// sqrt(r_eff delta) being the half width of the Hertz contact; at
// delta = r_eff the law has the linear law's k_n.
//
// Why this damping: LAMMPS's hertz/history scales the dashpot by
// sqrt(r_eff delta) like the spring, which makes e_n fall with the impact
// speed. With the dashpot scaled by the square root of that, (r_eff
// delta)^(1/4), the equation of a head-on contact, written in its own
// units (overlap L = v T, time T = (m_eff / (k_n sqrt(r_eff)))^(2/5)
// v^(-1/5)), is
//   x'' = -x^(3/2) - beta x^(1/4) x',  x(0) = 0, x'(0) = 1,
//   beta = eta_n / sqrt(m_eff k_n),
// which contains neither the speed nor r_eff: e_n is a function of beta
// alone (Tsuji's alpha) and the collision time scales as v^(-1/5). The law
// integrates that equation once (tsuji_contact) for e_n, the collision
// time and the peak overlap.
#pragma once

#include <cmath>

#include "dem/contact_law.h"

namespace granudrag::dem {

// The head-on contact in its own units (above): its duration, largest
// overlap and exit speed -x'(end). RK4 with step 1e-4 (the duration is about
// 3.2); the end, x = 0, is placed by cubic Hermite interpolation of the last
// step. e = 0 when the overlap stops shrinking before it reaches 0.
struct TsujiContact {
  double duration = 0, peak = 0, restitution = 0;
};
inline TsujiContact tsuji_contact(double beta) {
  auto accel = [beta](double x, double v) {
    const double xp = x > 0.0 ? x : 0.0;
    return -xp * std::sqrt(xp) - beta * std::sqrt(std::sqrt(xp)) * v;
  };
  const double h = 1e-4;
  double x = 0.0, v = 1.0, s = 0.0;
  TsujiContact out;
  for (int step = 0; step < 10000000; ++step) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (xn > out.peak) out.peak = xn;
    if (step > 0 && xn <= 0.0) {
      // Hermite cubic through (x, v) at 0 and (xn, vn) at 1 (in units of
      // h): its root in (0, 1] by bisection, and the speed there.
      auto hx = [&](double u) {
        const double u2 = u * u, u3 = u2 * u;
        return (2 * u3 - 3 * u2 + 1) * x + (u3 - 2 * u2 + u) * h * v + (-2 * u3 + 3 * u2) * xn +
               (u3 - u2) * h * vn;
      };
      double lo = 0.0, hi = 1.0;
      for (int b = 0; b < 60; ++b) {
        const double mid = 0.5 * (lo + hi);
        (hx(mid) > 0.0 ? lo : hi) = mid;
      }
      const double u = 0.5 * (lo + hi);
      out.duration = s + u * h;
      out.restitution = -(v + u * (vn - v));
      return out;
    }
    if (vn >= 0.0 && xn < out.peak) {  // stopped on the way out: no rebound
      out.duration = s + h;
      out.restitution = 0.0;
      return out;
    }
    x = xn;
    v = vn;
    s += h;
  }
  out.duration = s;
  return out;
}

struct HertzMindlinTsuji {
  static constexpr const char* kName = "hertz_mindlin";
  static constexpr ContactLaw kLaw = ContactLaw::HertzMindlinTsuji;
  static constexpr bool kUsesEffectiveRadius = true;

  double kn = 1.0;  // k_n (the force is k_n sqrt(r_eff delta) delta)
  double kt = 1.0;  // k_n
  double eta_n =
      1.0;  // sqrt(m k_n) (the dashpot is eta_n (r_eff delta)^(1/4), d^(1/2) sqrt(m k_n))
  double eta_t = 1.0;  // sqrt(m k_n)
  double mu = 0.2;     // 1

  static HertzMindlinTsuji from(const ContactParams& c) {
    return {c.kn, c.kt, c.eta_n, c.eta_t, c.mu};
  }

  template <class V>
  [[gnu::always_inline]] inline BasicContactForce<V> evaluate(const BasicContactKinematics<V>& k,
                                                              V& xi) const {
    // A pair that does not touch (overlap <= 0) is evaluated too and its
    // result discarded by the caller; the clamp keeps its square roots real.
    const V a = lane_sqrt(k.r_eff * select(k.overlap > 0.0, k.overlap, V{}));  // sqrt(r_eff delta)
    const V q = lane_sqrt(a);  // (r_eff delta)^(1/4)
    const V kt_now = kt * a, eta_t_now = eta_t * q;
    BasicContactForce<V> f;
    f.fn = kn * a * k.overlap - eta_n * q * k.vn;
    const V xi_trial = xi + k.dxi;
    const V ft_trial = -kt_now * xi_trial - eta_t_now * k.vt;
    const V cap = mu * select(f.fn > 0.0, f.fn, V{});
    const V ft_cap = lane_copysign(cap, ft_trial);
    // 0/0 where k_t sqrt(r_eff delta) = 0: discarded by the select.
    const V xi_cap = select(kt_now > 0.0, -(ft_cap + eta_t_now * k.vt) / kt_now, V{});
    f.sliding = lane_fabs(ft_trial) > cap;
    f.ft = select(f.sliding, ft_cap, ft_trial);
    xi = select(f.sliding, xi_cap, xi_trial);
    return f;
  }

  // Tsuji's e(beta), beta = eta_n / sqrt(m_eff k_n): the same at every
  // impact speed and for every r_eff.
  double normal_restitution(double m_eff) const {
    return tsuji_contact(eta_n / std::sqrt(m_eff * kn)).restitution;
  }
  // The tangential spring and dashpot alone, in the same form.
  double tangential_restitution(double m_eff) const {
    if (!(kt > 0.0)) return 0.0;
    return tsuji_contact(eta_t / std::sqrt(m_eff * kt)).restitution;
  }
  // The time unit of the contact equation at impact speed v, t0.
  double contact_time_unit(double m_eff, double r_eff, double v_impact) const {
    return std::pow(m_eff / (kn * std::sqrt(r_eff)), 0.4) * std::pow(v_impact, -0.2);
  }
  // t_c = T(v) s_c(beta), falling as v^(-1/5).
  double collision_time(double m_eff, double r_eff, double v_impact) const {
    return contact_time_unit(m_eff, r_eff, v_impact) *
           tsuji_contact(eta_n / std::sqrt(m_eff * kn)).duration;
  }
  ContactStiffness stiffest(double r_eff, double max_overlap) const {
    const double a = std::sqrt(r_eff * max_overlap), q = std::sqrt(a);
    return {1.5 * kn * a, kt * a, eta_n * q, eta_t * q};  // d F_n / d delta = 1.5 k_n a
  }
  // The contact whose largest overlap is max_overlap, the fastest the
  // watchdog lets through: its speed from L x_peak = max_overlap with
  // L = v T(v) = (m_eff / (k_n sqrt(r_eff)))^(2/5) v^(4/5).
  double shortest_collision_time(double m_eff, double r_eff, double max_overlap) const {
    const TsujiContact c = tsuji_contact(eta_n / std::sqrt(m_eff * kn));
    const double length = std::pow(m_eff / (kn * std::sqrt(r_eff)), 0.4);
    const double v = std::pow(max_overlap / (c.peak * length), 1.25);
    return contact_time_unit(m_eff, r_eff, v) * c.duration;
  }
};

}  // namespace granudrag::dem
