// Parameters of the DEM engine, each with its unit, and the quantities derived
// from them (effective masses, collision time, default time step, stability
// bounds).
//
// Units: small diameter d = 1, small mass m = 1, normal stiffness k_n = 1,
// time t0 = sqrt(m / k_n). Forces are in k_n d, velocities in d / t0,
// energies in k_n d^2, damping coefficients in sqrt(m k_n).
//
// The defaults are the paper's (Sec. 2): D = 10 d, size ratio 1.4, equal
// areal density (m_i proportional to d_i^2), k_t = k_n, eta_n = eta_t =
// 1.0 sqrt(m k_n) (e_n = exp(-pi) = 0.0432 for a small-small pair),
// mu = mu_b = 0.2, g = 1e-4 k_n d / m.
#pragma once

#include <cstdint>
#include <string>

namespace granudrag::dem {

// What a physical setup is: the box, the mobile counts and the intruders.
// Another module solves the system size (paper App. A); the engine takes Lx,
// Ly and the counts as given.
struct Scene {
  double lx = 62.0;      // box width (periodic in x), d; an integer multiple of small_diameter when
                         // walls are on
  double ly = 94.98383;  // distance between the wall lines y = -ly/2 and y = +ly/2, d
  std::int64_t n_small = 1938;  // mobile disks of diameter small_diameter, 1
  std::int64_t n_large = 1938;  // mobile disks of diameter large_diameter, 1
  double small_diameter = 1.0;  // d
  double large_diameter = 1.4;  // d
  double small_mass =
      1.0;  // m; every disk has mass small_mass (d_i / small_diameter)^2 (equal areal density)
  bool walls = true;  // bumpy walls: lx / small_diameter fixed small disks on each line y = +-ly/2,
                      // spaced small_diameter
  int n_intruders = 2;              // 0, 1, 2 or 3
  double intruder_diameter = 10.0;  // D, d; mass (D/d)^2 m
  double intruder_density =
      1.0;  // intruder areal density over the disks': M = density (D/d)^2 m, 1
  double intruder_spacing = 20.0;  // Delta, d: centres at (0, +-Delta/2) for two, (0, 0) and (0,
                                   // +-Delta) for three, (0, 0) for one
};

// The paper scene for two intruders at phi = 0.80 (App. A: Lx = 62 d,
// Ly = nu L^2 / Lx with L the root of Eq. A.6, 1938 + 1938 mobile disks,
// 124 wall disks).
Scene paper_scene();

// Which contact law the pair loops evaluate (dem/contact_laws.h).
enum class ContactLaw {
  LinearSpringDashpot,  // default: the paper's Eqs. 2-3 (contact_law.h)
  HertzMindlinTsuji,    // stiffness and damping growing with the overlap (contact_law_hertz.h)
};

// The contact law and its parameters: the paper's linear spring-dashpot law
// with Coulomb friction (Eqs. 2-3) by default. For the Hertz-Mindlin law the
// stiffnesses are scaled by sqrt(r_eff delta) and the dashpots by
// (r_eff delta)^(1/4) (contact_law_hertz.h).
struct ContactParams {
  ContactLaw law = ContactLaw::LinearSpringDashpot;
  double kn = 1.0;     // normal stiffness k_n, k_n (force per overlap)
  double kt = 1.0;     // tangential stiffness k_t, k_n
  double eta_n = 1.0;  // normal dashpot eta_n, sqrt(m k_n)
  double eta_t = 1.0;  // tangential dashpot eta_t, sqrt(m k_n)
  double mu = 0.2;     // inter-particle Coulomb coefficient, 1
};

enum class BottomFriction {
  Implicit,  // default: stick (v = 0 exactly) when the trial speed is within mu_b g dt, else remove
             // mu_b g dt along v
  NaiveSign,  // explicit -mu_b m g v/|v|, kept for comparison (jitters around v = 0)
  Off,        // no bottom friction
};

enum class IntruderMotion {
  RigidGroup,   // default: all intruders share one x velocity (total mass, total force), spacing
                // fixed
  Independent,  // each intruder moves in x under its own contact force plus F_drag
};

// Everything the integrator needs besides the scene and the state.
struct DynamicsParams {
  ContactParams contact;
  double mu_bottom = 0.2;   // mu_b, 1
  double gravity = 1.0e-4;  // g, k_n d / m
  BottomFriction bottom_friction = BottomFriction::Implicit;
  bool rotation = false;  // rotational degrees of freedom of the mobile disks (inertia m r^2 / 2);
                          // intruders never rotate
  IntruderMotion intruder_motion = IntruderMotion::RigidGroup;
  double drag_force = 0.0;          // F_drag on each intruder along +x, k_n d
  double dt = 0.0;                  // time step, t0; 0 selects automatic_time_step()
  double neighbor_skin = 0.3;       // Verlet skin of the disk-disk neighbour list, d
  double contact_skin = 0.0;        // skin of the contact list the pair loop runs over, drawn from
                                    // the neighbour list; 0 < contact_skin <= neighbor_skin, or 0
                                    // for neighbor_skin / 5; never changes results, d
  int contact_draw_min_steps = 15;  // a bed that would draw its contact list more often than
                                    // every this many steps runs the neighbour list itself
                                    // (>= 0; 0: always draw); never changes results, steps
  double touch_skin = 0.002;        // pairs of the contact list within this of touching at a draw
                                    // run the full pair loop; the others are only tested for
                                    // contact each step (>= 0); never changes results, d
  int padded_gather_min_disks = 8192;  // with more disks than this per thread (threads), the
                                       // pair forces are gathered over fixed slots per disk
                                       // (>= 0; 0: always); never changes results, disks
  double intruder_skin = 1.0;          // Verlet skin of the intruder candidate lists, d
  double max_overlap_fraction =
      0.25;         // watchdog: overlap / smaller diameter of the pair above this stops the run, 1
  int threads = 1;  // OpenMP threads; never changes results
};

// Effective mass m_i m_j / (m_i + m_j); a fixed partner has infinite mass.
double effective_mass(double mi, double mj);

// The contact list's skin that p asks for: contact_skin, or neighbor_skin / 5
// when it is 0, d.
double resolve_contact_skin(const DynamicsParams& p);

// The contact law's value of the config key contact.law ("linear",
// "hertz_mindlin"), and back (std::invalid_argument for another name).
const char* contact_law_name(ContactLaw law);
ContactLaw contact_law_named(const std::string& name);

// Normal restitution of a head-on contact of effective mass m_eff under the
// law of c: exp(-pi) = 0.0432 for the paper's small-small pair (m_eff =
// m/2). Both laws give one value at every impact speed, 1.
double normal_restitution(const ContactParams& c, double m_eff);
// The same for the tangential spring and dashpot alone (the e_t of Eq. 4), 1.
double tangential_restitution(const ContactParams& c, double m_eff);

// Duration of a head-on contact of effective mass m_eff and radius r_eff
// (d) at impact speed v (d/t0) under the law of c; for the linear law
// pi / sqrt(k_n/m_eff - (eta_n/(2 m_eff))^2) at any speed (the undamped
// half period when over-damped), t0.
double collision_time(const ContactParams& c, double m_eff, double r_eff, double v_impact);

// The collision time the automatic step resolves: the shortest of a
// small-small contact (m_eff = m/2, r_eff = d/4) the watchdog lets through
// (overlap up to max_overlap_fraction d), t0. Pi t0 for the paper's
// parameters.
double shortest_collision_time(const Scene& scene, const DynamicsParams& p);

// Default time step t_c / 50 of the small-small pair: 0.0628 t0 for the
// paper's parameters (see docs: e_n within 1.3% of exp(-pi) there).
inline constexpr double kStepsPerCollision = 50.0;
double default_time_step(const Scene& scene, const ContactParams& c);

// The automatic time step: `tc_fraction` times the small-small collision
// time, where t_c is capped at the undamped full period 2 pi sqrt(m_eff/k_n)
// (t_c diverges at critical damping and is undefined beyond it), and never
// more than 1/8 of either spring bound or 1/4 of either dashpot bound of
// check_time_step() (strong damping, e_n -> 0, would otherwise put the step
// beyond the explicit dashpot limit 2 m_eff/eta). For the paper's parameters
// (t_c = pi t0) none of the caps binds: dt = tc_fraction pi t0, 0.0628 t0 at
// the default fraction 1/50, with or without rotation.
double automatic_time_step(const Scene& scene, const DynamicsParams& p,
                           double tc_fraction = 1.0 / kStepsPerCollision);

// Stability bounds of the explicit scheme for the lightest pair (the
// small-small pair: m_eff = m/2; with rotation the tangential effective mass
// is m/6): spring 2 sqrt(m_eff / k), dashpot 2 m_eff / eta, with the law's
// stiffest k and eta up to the watchdog's overlap (the linear law's are its
// constants). Throws
// std::invalid_argument naming the violated bound when dt is not below both.
void check_time_step(double dt, const Scene& scene, const DynamicsParams& p);

// dt actually used: p.dt or the default, then checked.
double resolve_time_step(const Scene& scene, const DynamicsParams& p);

// Checks the scene (counts, box, spacing, wall commensurability); throws
// std::invalid_argument with the offending value and the allowed range.
void validate_scene(const Scene& scene);

// The instruction set the engine's hot loops were compiled for:
// "x86-64-v3 (AVX2, vectorised loops)" or "x86-64 (SSE2, two-lane loops)";
// both give the same bits.
const char* engine_isa();

// Areal packing fraction as defined in App. A: mobile disks, half of every
// wall disk and the intruders over lx * ly, 1.
double nominal_packing_fraction(const Scene& scene);

// Disk masses implied by the scene, m.
double disk_mass(const Scene& scene, double diameter);

// Number of wall disks (both walls together), 1.
std::int64_t wall_count(const Scene& scene);

// y coordinates of the intruder centres, d.
double intruder_y(const Scene& scene, int k);

}  // namespace granudrag::dem
