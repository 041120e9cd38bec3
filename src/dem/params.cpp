#include "dem/params.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dem/contact_laws.h"

namespace granudrag::dem {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

Scene paper_scene() {
  // App. A with N = 4000, phi = 0.80, nu = 3/2, two intruders of D = 10 d:
  // on the branch floor(L) = 62, L^2 = C - b * 62.
  Scene s;
  const double phi = 0.80, nu = 1.5, n_all = 4000.0, size_ratio = 1.4;
  const double b = kPi * size_ratio * size_ratio / (4.0 * phi * nu);
  const double c = kPi * 2.0 * 100.0 / (4.0 * phi * nu) +
                   kPi * (1.0 + size_ratio * size_ratio) * n_all / (8.0 * phi * nu);
  const double l2 = c - b * 62.0;
  s.lx = 62.0;
  s.ly = nu * l2 / 62.0;
  s.n_small = 1938;
  s.n_large = 1938;
  s.n_intruders = 2;
  s.intruder_diameter = 10.0;
  s.intruder_spacing = 20.0;
  return s;
}

double resolve_contact_skin(const DynamicsParams& p) {
  return p.contact_skin == 0.0 ? 0.2 * p.neighbor_skin : p.contact_skin;
}

double effective_mass(double mi, double mj) {
  if (!std::isfinite(mi)) return mj;
  if (!std::isfinite(mj)) return mi;
  return mi * mj / (mi + mj);
}

double linear_oscillator_contact_time(double k, double eta, double m_eff) {
  const double gamma = eta / (2.0 * m_eff);
  const double w2 = k / m_eff - gamma * gamma;
  if (w2 <= 0.0) return kPi * std::sqrt(m_eff / k);
  return kPi / std::sqrt(w2);
}

double linear_oscillator_restitution(double k, double eta, double m_eff) {
  const double gamma = eta / (2.0 * m_eff);
  const double w2 = k / m_eff - gamma * gamma;
  if (w2 <= 0.0) return 0.0;
  return std::exp(-gamma * kPi / std::sqrt(w2));
}

const char* contact_law_name(ContactLaw law) {
  ContactParams c;
  c.law = law;
  return with_contact_law(c, [](const auto& l) { return std::decay_t<decltype(l)>::kName; });
}

ContactLaw contact_law_named(const std::string& name) {
  std::string allowed;
#define GRANUDRAG_LAW_NAMED(Law)            \
  if (name == Law::kName) return Law::kLaw; \
  allowed += (allowed.empty() ? "" : ", ") + std::string(Law::kName);
  GRANUDRAG_CONTACT_LAWS(GRANUDRAG_LAW_NAMED)
#undef GRANUDRAG_LAW_NAMED
  throw std::invalid_argument("dem: unknown contact law '" + name + "' (allowed: " + allowed + ")");
}

double normal_restitution(const ContactParams& c, double m_eff) {
  return with_contact_law(c, [&](const auto& law) { return law.normal_restitution(m_eff); });
}

double tangential_restitution(const ContactParams& c, double m_eff) {
  return with_contact_law(c, [&](const auto& law) { return law.tangential_restitution(m_eff); });
}

double collision_time(const ContactParams& c, double m_eff, double r_eff, double v_impact) {
  return with_contact_law(
      c, [&](const auto& law) { return law.collision_time(m_eff, r_eff, v_impact); });
}

double disk_mass(const Scene& scene, double diameter) {
  const double r = diameter / scene.small_diameter;
  return scene.small_mass * r * r;
}

namespace {

// The lightest pair, small-small, and the largest overlap the watchdog lets
// through: what the time-step bounds are computed for.
struct LightestPair {
  double m_eff_n, m_eff_t, r_eff, max_overlap;
};
LightestPair lightest_pair(const Scene& scene, const DynamicsParams& p) {
  const double m = scene.small_mass;
  const double m_eff_n = effective_mass(m, m);
  // With rotation a tangential contact force also spins both disks: the
  // tangential effective mass is 1 / (3/m + 3/m) = m/6 for disks (I = m r^2/2).
  const double m_eff_t = p.rotation ? m / 6.0 : m_eff_n;
  return {m_eff_n, m_eff_t, 0.25 * scene.small_diameter,
          p.max_overlap_fraction * scene.small_diameter};
}

}  // namespace

double shortest_collision_time(const Scene& scene, const DynamicsParams& p) {
  const LightestPair l = lightest_pair(scene, p);
  return with_contact_law(p.contact, [&](const auto& law) {
    return law.shortest_collision_time(l.m_eff_n, l.r_eff, l.max_overlap);
  });
}

double default_time_step(const Scene& scene, const ContactParams& c) {
  DynamicsParams p;
  p.contact = c;
  return automatic_time_step(scene, p);
}

double automatic_time_step(const Scene& scene, const DynamicsParams& p, double tc_fraction) {
  const LightestPair l = lightest_pair(scene, p);
  const ContactStiffness c = with_contact_law(
      p.contact, [&](const auto& law) { return law.stiffest(l.r_eff, l.max_overlap); });
  const double m_eff_n = l.m_eff_n, m_eff_t = l.m_eff_t;
  const double tc =
      std::min(shortest_collision_time(scene, p), 2.0 * kPi * std::sqrt(m_eff_n / c.kn));
  double dt = tc_fraction * tc;
  dt = std::min(dt, 2.0 * std::sqrt(m_eff_n / c.kn) / 8.0);
  if (c.kt > 0) dt = std::min(dt, 2.0 * std::sqrt(m_eff_t / c.kt) / 8.0);
  if (c.eta_n > 0) dt = std::min(dt, 2.0 * m_eff_n / c.eta_n / 4.0);
  if (c.eta_t > 0) dt = std::min(dt, 2.0 * m_eff_t / c.eta_t / 4.0);
  return dt;
}

void check_time_step(double dt, const Scene& scene, const DynamicsParams& p) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("dem: time step dt = " + fmt(dt) +
                                " t0 must be positive and finite");
  const LightestPair l = lightest_pair(scene, p);
  const ContactStiffness c = with_contact_law(
      p.contact, [&](const auto& law) { return law.stiffest(l.r_eff, l.max_overlap); });
  const double m_eff_n = l.m_eff_n, m_eff_t = l.m_eff_t;
  struct Bound {
    const char* what;
    double value;
  };
  const Bound bounds[] = {
      {"normal spring 2 sqrt(m_eff/k_n)", 2.0 * std::sqrt(m_eff_n / c.kn)},
      {"tangential spring 2 sqrt(m_eff_t/k_t)",
       c.kt > 0 ? 2.0 * std::sqrt(m_eff_t / c.kt) : std::numeric_limits<double>::infinity()},
      {"normal dashpot 2 m_eff/eta_n",
       c.eta_n > 0 ? 2.0 * m_eff_n / c.eta_n : std::numeric_limits<double>::infinity()},
      {"tangential dashpot 2 m_eff_t/eta_t",
       c.eta_t > 0 ? 2.0 * m_eff_t / c.eta_t : std::numeric_limits<double>::infinity()},
  };
  for (const Bound& b : bounds) {
    if (!(dt < b.value)) {
      throw std::invalid_argument(
          "dem: time step dt = " + fmt(dt) + " t0 is beyond the stability bound of the " + b.what +
          " = " + fmt(b.value) + " t0 (small-small pair, " + contact_law_name(p.contact.law) +
          " law); the automatic step (dt = 0) is " + fmt(automatic_time_step(scene, p)) + " t0");
    }
  }
}

double resolve_time_step(const Scene& scene, const DynamicsParams& p) {
  const double dt = p.dt > 0.0 ? p.dt : automatic_time_step(scene, p);
  if (p.dt < 0.0)
    throw std::invalid_argument("dem: time step dt = " + fmt(p.dt) +
                                " t0 must be positive (0 selects the default)");
  check_time_step(dt, scene, p);
  return dt;
}

const char* engine_isa() {
#if defined(__AVX2__)
  return "x86-64-v3 (AVX2, vectorised loops)";
#else
  return "x86-64 (SSE2, two-lane loops)";
#endif
}

std::int64_t wall_count(const Scene& scene) {
  if (!scene.walls) return 0;
  return 2 * static_cast<std::int64_t>(std::llround(scene.lx / scene.small_diameter));
}

double intruder_y(const Scene& scene, int k) {
  if (scene.n_intruders == 2)
    return k == 0 ? -0.5 * scene.intruder_spacing : 0.5 * scene.intruder_spacing;
  if (scene.n_intruders == 3) return (k - 1) * scene.intruder_spacing;
  return 0.0;
}

void validate_scene(const Scene& s) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("dem: scene " + what); };
  if (!(s.lx > 0) || !std::isfinite(s.lx)) bad("lx = " + fmt(s.lx) + " d must be positive");
  if (!(s.ly > 0) || !std::isfinite(s.ly)) bad("ly = " + fmt(s.ly) + " d must be positive");
  if (s.n_small < 0 || s.n_large < 0) bad("mobile counts must be >= 0");
  if (!(s.small_diameter > 0) || !(s.large_diameter > 0)) bad("diameters must be positive");
  if (!(s.small_mass > 0)) bad("small_mass must be positive");
  if (s.n_intruders < 0 || s.n_intruders > 3)
    bad("n_intruders = " + std::to_string(s.n_intruders) + " must be in [0, 3]");
  if (s.n_intruders > 0 && !(s.intruder_diameter > 0)) bad("intruder_diameter must be positive");
  if (s.n_intruders > 0 && !(s.intruder_density > 0 && std::isfinite(s.intruder_density)))
    bad("intruder_density = " + fmt(s.intruder_density) + " must be positive");
  if (s.n_intruders >= 2 && !(s.intruder_spacing >= s.intruder_diameter))
    bad("intruder_spacing = " + fmt(s.intruder_spacing) +
        " d must be >= intruder_diameter = " + fmt(s.intruder_diameter) + " d");
  if (s.walls) {
    const double n = s.lx / s.small_diameter;
    if (std::fabs(n - std::round(n)) > 1e-9 * n)
      bad("lx = " + fmt(s.lx) +
          " d must be an integer multiple of the small diameter (wall disks spaced d)");
  }
  const double dmax = std::max(s.small_diameter, s.large_diameter);
  if (s.lx < 3.0 * dmax) bad("lx = " + fmt(s.lx) + " d must be at least 3 large diameters");
  if (s.n_intruders > 0) {
    const double extent =
        s.intruder_diameter +
        (s.n_intruders - 1) * (s.n_intruders == 2 ? s.intruder_spacing : 2 * s.intruder_spacing);
    if (s.walls && extent >= s.ly)
      bad("intruders do not fit between the walls (ly = " + fmt(s.ly) + " d)");
    if (s.lx < s.intruder_diameter + 2.0 * dmax)
      bad("lx = " + fmt(s.lx) + " d is too small for the intruder diameter");
  }
}

double nominal_packing_fraction(const Scene& s) {
  const double area_disks = kPi / 4.0 *
                            (static_cast<double>(s.n_small) * s.small_diameter * s.small_diameter +
                             static_cast<double>(s.n_large) * s.large_diameter * s.large_diameter);
  const double area_walls =
      kPi / 8.0 * static_cast<double>(wall_count(s)) * s.small_diameter * s.small_diameter;
  const double area_intruders =
      kPi / 4.0 * s.n_intruders * s.intruder_diameter * s.intruder_diameter;
  return (area_disks + area_walls + area_intruders) / (s.lx * s.ly);
}

}  // namespace granudrag::dem
