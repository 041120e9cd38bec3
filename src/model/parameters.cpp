#include "model/parameters.h"

#include <limits>

namespace granudrag::model {

namespace {

using io::ParamSpec;
using io::Range;
using io::Value;
using io::ValueType;

constexpr double kInf = std::numeric_limits<double>::infinity();

Range open_closed(double lo, double hi) {
  return Range{lo, hi, true, false};
}
Range open_open(double lo, double hi) {
  return Range{lo, hi, true, true};
}
Range closed(double lo, double hi) {
  return Range{lo, hi, false, false};
}

ParamSpec real(std::string key, double def, std::string unit, Range r, std::string doc) {
  return ParamSpec{
      std::move(key), ValueType::Real, Value{def}, std::move(unit), std::move(doc), r, {}, 0};
}
ParamSpec integer(std::string key, std::int64_t def, std::string unit, Range r, std::string doc) {
  return ParamSpec{
      std::move(key), ValueType::Int, Value{def}, std::move(unit), std::move(doc), r, {}, 0};
}
ParamSpec choice(std::string key, std::string def, std::vector<std::string> choices,
                 std::string doc) {
  return ParamSpec{std::move(key),        ValueType::String,
                   Value{std::move(def)}, "",
                   std::move(doc),        {},
                   std::move(choices),    0};
}
ParamSpec boolean(std::string key, bool def, std::string doc) {
  return ParamSpec{std::move(key), ValueType::Bool, Value{def}, "", std::move(doc), {}, {}, 0};
}
io::Schema build() {
  io::Schema s;
  // --- the physical scene (Sec. 2, App. A)
  s.add(integer("scene.N", 4000, "1", closed(4, 1e8),
                "number of disks, small + large + wall disks (App. A counts the wall)"));
  s.add(real("scene.phi", 0.80, "1", open_open(0.0, 0.9),
             "packing fraction of the box, intruders and half wall disks included"));
  s.add(real("scene.aspect_ratio", 1.5, "1", open_closed(0.0, 100.0),
             "nu: target aspect ratio Ly/Lx of the box (App. A)"));
  s.add(real("scene.size_ratio", 1.4, "1", closed(1.0, 10.0),
             "diameter of the large disks over d (number ratio 1:1, equal areal density)"));
  s.add(real("scene.D", 10.0, "d", open_closed(0.0, 1000.0), "intruder diameter"));
  s.add(real("scene.intruder_density", 1.0, "1", open_closed(0.0, 1e3),
             "intruder areal density over the disks': M = density (D/d)^2 m (paper: 1)"));
  s.add(integer("scene.N_intruder", 2, "1", closed(1, 3),
                "number of intruders: one at y = 0, two at +-Delta/2, three at 0 and +-Delta"));
  s.add(real("scene.Delta", 20.0, "d", open_closed(0.0, 1e4),
             "centre-to-centre distance of neighbouring intruders (along y)"));
  // --- contact law (Eqs. 2-3)
  ParamSpec law = choice("contact.law", "linear", {"linear", "hertz_mindlin"},
                         "linear: the paper's spring-dashpot, Eqs. (2)-(3); hertz_mindlin: "
                         "stiffnesses times sqrt(r_eff delta) and dashpots times "
                         "(r_eff delta)^(1/4) (Tsuji damping: e_n independent of the speed)");
  law.manifest_omits_default = true;  // added after the linear law's artifacts
  s.add(std::move(law));
  s.add(
      real("contact.k_n", 1.0, "k_n", open_closed(0.0, 1e6), "normal spring constant (the unit)"));
  s.add(real("contact.k_t", 1.0, "k_n", closed(0.0, 1e6), "tangential spring constant"));
  s.add(real("contact.eta_n", 1.0, "sqrt(m k_n)", closed(0.0, 1e6),
             "normal dashpot (paper: e_n = exp(-pi) for a small-small pair)"));
  s.add(real("contact.eta_t", 1.0, "sqrt(m k_n)", closed(0.0, 1e6), "tangential dashpot"));
  s.add(real("contact.mu", 0.2, "1", closed(0.0, 10.0), "interparticle Coulomb friction"));
  s.add(boolean("contact.rotation", true,
                "integrate disk rotation (inertia m r^2/2, torques from the tangential force); "
                "the paper's Eq. (1) shows none, but only rotating disks give its yield force "
                "(docs/log/2026-12-13-yield-study.md)"));
  // --- bottom friction (Eq. 1)
  s.add(real("bottom.mu_b", 0.2, "1", closed(0.0, 10.0), "bottom-plate Coulomb friction"));
  s.add(real("bottom.g", 1e-4, "k_n d/m", closed(0.0, 1.0), "gravitational acceleration"));
  s.add(choice("bottom.law", "implicit", {"implicit", "sign"},
               "implicit: stick exactly below threshold; sign: naive -mu_b m g v/|v|"));
  // --- intruders
  s.add(choice("intruder.motion", "rigid", {"rigid", "independent"},
               "rigid: the intruders move together at fixed spacing; independent: each in x"));
  // --- time integration
  s.add(real("integration.dt", 0.0, "sqrt(m/k_n)", closed(0.0, 1e3),
             "time step; 0 means automatic: tc_fraction times the small-small collision time, "
             "capped by the stability bounds (dem::automatic_time_step)"));
  s.add(real("integration.tc_fraction", 0.02, "1", open_closed(0.0, 0.5),
             "dt as a fraction of the shortest collision time t_c when dt = 0"));
  // --- packing
  s.add(integer("pack.seed", 1, "1", closed(0, 4.6e18), "seed of the counter-based generator"));
  s.add(real("pack.max_overlap", 1e-3, "d", open_closed(0.0, 0.5),
             "largest overlap allowed at the end of packing"));
  // --- equilibration
  s.add(real("equilibrate.ke_threshold", 1e-12, "k_n d^2", open_closed(0.0, 1.0),
             "equilibration ends when the kinetic energy per disk stays below this"));
  s.add(real("equilibrate.max_time", 5000.0, "sqrt(m/k_n)", open_closed(0.0, 1e7),
             "equilibration gives up (and ends) after this much simulated time"));
  // --- drag (Sec. 3.1)
  s.add(real("drag.force", 2.5e-2, "k_n d", open_closed(0.0, 0.5),
             "drag force F_drag on each intruder"));
  s.add(real("drag.sample_interval", 1.0, "sqrt(m/k_n)", open_closed(0.0, 1e4),
             "time between samples of the intruder position, velocity and forces"));
  s.add(real("drag.max_time", 1.6e4, "sqrt(m/k_n)", open_closed(0.0, 1e7),
             "longest drag run; it stops earlier when V reaches its target error or is stuck "
             "(a run that ends here is flagged stop_reason = max_time in its steady artifact)"));
  s.add(real("drag.target_rel_error", 0.02, "1", open_open(0.0, 1.0),
             "a drag run stops once the relative error of the steady V is below this"));
  s.add(real("drag.min_time", 8000.0, "sqrt(m/k_n)", closed(0.0, 1e7),
             "a drag run is not declared converged before this time (V relaxes over "
             "~5000-8000 t0 at F = 0.03-0.05 k_n d with rotating disks); stuck runs stop earlier"));
  s.add(real("drag.check_interval", 100.0, "sqrt(m/k_n)", open_closed(0.0, 1e5),
             "how often the stop rule looks at the series"));
  s.add(integer("drag.snapshot_pairs", 0, "1", closed(0, 100),
                "pairs of position snapshots snapshot_gap apart, taken after the run stops"));
  s.add(real("drag.snapshot_gap", 50.0, "sqrt(m/k_n)", open_closed(0.0, 1e5),
             "time between the two snapshots of a pair (Fig. 3: 50)"));
  // --- the trajectory behind the drag movie
  s.add(integer("frames.count", 150, "1", closed(1, 10000),
                "frames recorded after a drag run's end (frame 0 is its final state)"));
  s.add(real("frames.interval", 20.0, "sqrt(m/k_n)", open_closed(0.0, 1e5), "time between frames"));
  // --- steady state and yield (Sec. 3.1)
  s.add(choice("steady.truncation", "mser5", {"mser5", "chodera"},
               "transient removal: MSER-5 (White 1997) or Chodera's rule (2016)"));
  s.add(real("steady.stuck_displacement", 0.01, "d", open_closed(0.0, 1e3),
             "intruders that travel less than this over stuck_window are stuck (at rest: an "
             "arrested pair moves exactly 0; a slower creep keeps the run going)"));
  s.add(real("steady.stuck_window", 500.0, "sqrt(m/k_n)", open_closed(0.0, 1e6),
             "the window of the stuck test (with 0.01 d: stuck means V < 2e-5 d/t0 over it)"));
  s.add(real("yield.initial_guess", 900.0, "1", open_closed(0.0, 1e6),
             "first probe of the yield search, in units of mu_b m g (paper: 9.2e2)"));
  s.add(real("yield.relative_width", 0.05, "1", open_open(0.0, 1.0),
             "the search stops when the bracket is narrower than this fraction of F_Y"));
  s.add(integer("yield.max_probes", 30, "1", closed(2, 200), "most drag runs one search may use"));
  s.add(real("yield.time_reference_mu_b", 0.2, "1", closed(0.0, 10.0),
             "below this mu_b the probes' drag.min_time and max_time are multiplied by it / mu_b "
             "(arrest near F_Y comes ~1/mu_b later); 0: never"));
  // --- stress fields and the Airy fit (Sec. 3.2, Sec. 4, App. C)
  s.add(integer("stress.seeds", 4, "1", closed(1, 64),
                "packings averaged: pack.seed, pack.seed + 1, ... each with its own drag run"));
  s.add(integer("stress.frames", 200, "1", closed(1, 1e6),
                "frames coarse-grained per seed, after the drag run, F_drag still on"));
  s.add(real("stress.frame_interval", 10.0, "sqrt(m/k_n)", open_closed(0.0, 1e5),
             "simulated time between frames (the first one interval after the drag run)"));
  s.add(choice("stress.kernel", "gauss_exp", {"gauss_exp", "gauss_sd"},
               "gauss_exp: exp(-r^2/w^2)/(pi w^2) (Zhang et al. 2010); gauss_sd: "
               "exp(-r^2/(2 w^2))/(2 pi w^2), w the per-axis standard deviation"));
  s.add(real("stress.width", 2.0, "d", open_closed(0.0, 20.0),
             "coarse-graining width w (paper: 2d)"));
  s.add(real("stress.cutoff", 4.0, "1", closed(2.0, 10.0),
             "kernel cut-off radius in units of stress.width"));
  s.add(choice("stress.kinetic", "fluctuation", {"fluctuation", "full"},
               "kinetic stress from v - V(r) (local mean velocity) or from v (Eq. 6 literally)"));
  s.add(choice("stress.intruder_bond", "contact_point", {"contact_point", "centre"},
               "intruder contacts integrated from the disk centre to the contact point, or along "
               "the whole branch to the intruder centre"));
  s.add(real("stress.grid_spacing", 1.0, "d", closed(0.1, 10.0),
             "field grid spacing (x: adjusted to divide Lx)"));
  s.add(integer("stress.surface_angles", 64, "1", closed(17, 4096),
                "bipolar angles on the ring around each intruder (uniform in vartheta)"));
  s.add(real("stress.surface_offset", 0.5, "d", closed(0.0, 10.0),
             "distance from the intruder surface of the ring where sigma_vartheta_vartheta is "
             "read from the coarse-grained field (a second ring at twice it gives its spread)"));
  s.add(real("stress.surface_width", 1.0, "d", closed(0.25, 10.0),
             "width w of the arc kernel exp(-s^2/w^2)/(sqrt(pi) w) that spreads each intruder "
             "contact force along the surface into a traction"));
  s.add(real("stress.drift_tolerance", 0.05, "d", closed(1e-6, 10.0),
             "a seed is static when its intruders move less than this over the averaging "
             "window (stress.frames x stress.frame_interval); only static seeds are averaged"));
  s.add(real("stress.settle_max_time", 20000.0, "sqrt(m/k_n)", closed(0.0, 1e7),
             "longest settling after the drag run, in windows of the averaging length, before "
             "a seed that never holds still is reported as creeping"));
  s.add(integer("fit.order", 8, "1", closed(8, 8),
                "highest Fourier order of the surface stresses and of Eq. (chi) (the paper's 8)"));
  s.add(real("fit.rank_tol", 1e-13, "1", open_open(0.0, 1.0),
             "singular values of the column-scaled C below this fraction of the largest count "
             "as zero; a rank below 35 is refused"));
  s.add(real("fit.max_cond", 1e8, "1", closed(1.0, 1e16),
             "largest 2-norm condition number of the column-scaled C accepted"));
  s.add(real("fit.region_half_size", 25.0, "d", open_closed(0.0, 1e3),
             "model amplitudes (lambda) over the square |x|, |y| <= this around the pair"));
  s.add(real("fit.surface_band", 2.0, "d", closed(0.0, 100.0),
             "... excluding points closer than this to either intruder surface"));
  // --- figures (style of figures/; each figure stage reads only its own keys and figures.*)
  auto real_list = [](std::string key, std::vector<double> def, std::string unit, Range r,
                      std::size_t min_size, std::string doc) {
    return ParamSpec{std::move(key),
                     ValueType::RealList,
                     Value{std::move(def)},
                     std::move(unit),
                     std::move(doc),
                     r,
                     {},
                     min_size};
  };
  s.add(real("figures.dpi", 300.0, "1/in", closed(50.0, 1200.0),
             "resolution of every figure (sizes are in inches and points, so only pixels change)"));
  s.add(
      real("figures.width", 3.4, "in", open_closed(0.0, 20.0), "figure width: the paper's column"));
  s.add(real("fig1.height", 3.2, "in", open_closed(0.0, 20.0),
             "Fig. 1 height (width follows the box)"));
  s.add(real("fig2.height", 4.8, "in", open_closed(0.0, 20.0),
             "Fig. 2 height (two panels stacked: spacing, then packing fraction)"));
  s.add(choice("fig2.axes", "linear", {"linear", "log"},
               "Fig. 2 axes; log shows stuck points (V = 0) as triangles on the bottom edge"));
  s.add(choice("fig2.eq4_mass", "small", {"small", "mean"},
               "m in Mm/(M+m) of Eq. (4): the small-disk mass or the mean disk mass"));
  s.add(real("fig2.eq4_F_Y", 0.0, "k_n d", closed(0.0, 0.5),
             "F_Y of the Eq. (4) line; 0: the midpoint of the single intruder's stuck-to-moving "
             "bracket (no line without one)"));
  s.add(real("fig3.force", 2.5e-2, "k_n d", open_closed(0.0, 0.5),
             "F_drag of the Fig. 3 runs (the paper's 2.5e-2; a steady state with disk rotation)"));
  s.add(real_list("fig3.Delta", {15.0, 20.0}, "d", open_closed(0.0, 1e4), 1,
                  "Delta of the Fig. 3 panels"));
  s.add(real("fig3.length_scale", 0.0, "1", closed(0.0, 1e6),
             "Fig. 3 drawn length over displacement; 0: the 99th percentile is drawn 1.5 d long"));
  s.add(real("fig3.line_width", 0.5, "pt", open_closed(0.0, 20.0),
             "Fig. 3 width of every displacement segment (the length carries |u|)"));
  s.add(real("fig3.half_height", 30.0, "d", open_closed(0.0, 1e4),
             "Fig. 3 panels show |y| <= this (the whole box width in x)"));
  s.add(real("fig4.height", 4.4, "in", open_closed(0.0, 20.0),
             "Fig. 4 height (two panels: F_Y, then F_Y / (mu_b m g))"));
  s.add(real("figA1.height", 2.4, "in", open_closed(0.0, 20.0), "Fig. A.1 height"));
  s.add(real("figfyd.height", 2.4, "in", open_closed(0.0, 20.0),
             "height of the F_Y-against-Delta figure"));
  s.add(real("figresid.width", 5.0, "in", open_closed(0.0, 20.0),
             "width of the residual maps (three columns: simulation, Airy, difference)"));
  s.add(real("figresid.half_size", 25.0, "d", open_closed(0.0, 1e3),
             "the residual maps show |x|, |y| <= this (the fit's region)"));
  s.add(real("figvt.width", 7.0, "in", open_closed(0.0, 20.0),
             "width of the V(t) sheet (two columns of a page; its height follows the grid)"));
  s.add(integer("figvt.windows", 40, "1", closed(4, 1000),
                "windows per run over which the V(t) sheet averages the speed"));
  s.add(real("movie.force", 3.0e-2, "k_n d", open_closed(0.0, 0.5),
             "F_drag of the drag movie's run (moving at the config's Delta and phi)"));
  s.add(real("movie.width", 6.0, "in", open_closed(0.0, 20.0),
             "width of a movie frame (the whole box at true aspect ratio, a colour bar)"));
  s.add(real("movie.dpi", 160.0, "1/in", closed(36.0, 600.0),
             "pixels per inch of the movie frames (the poster PNG uses figures.dpi)"));
  s.add(integer("movie.fps", 12, "1/s", closed(1, 120), "frames per second of playback"));
  s.add(integer("movie.crf", 25, "1", closed(0, 51),
                "x264 constant rate factor of the movie (lower: larger file, sharper)"));
  s.add(real_list(
      "figchain.forces", {1.6e-2, 3.0e-2}, "k_n d", open_closed(0.0, 0.5), 1,
      "F_drag of the force-chain panels (the paper's stuck pair at 1.6e-2, a moving one)"));
  s.add(real("figchain.width", 7.0, "in", open_closed(0.0, 20.0),
             "width of the force-chain figure (panels side by side; its height follows)"));
  s.add(real("figchain.half_height", 30.0, "d", open_closed(0.0, 1e4),
             "the force-chain panels show |y| <= this (the whole box width in x)"));
  s.add(real("figchain.max_width", 2.0, "pt", open_closed(0.0, 20.0),
             "line width of the largest normal force of the force-chain figure"));
  s.add(real("figchain.force_scale", 0.0, "k_n d", closed(0.0, 0.5),
             "normal force drawn figchain.max_width wide (linear below, capped above); 0: the "
             "largest normal force over the panels"));
  s.add(real("figbox.height", 6.6, "in", open_closed(0.0, 20.0),
             "height of the box-size figure (three panels: F_Y, V, strip widths against Lx)"));
  s.add(real("figgap.width", 7.0, "in", open_closed(0.0, 20.0),
             "width of the gap figure (two rows of three panels: a page, not a column)"));
  s.add(real("figgap.height", 4.6, "in", open_closed(0.0, 20.0), "height of the gap figure"));
  s.add(real("figlift.height", 4.8, "in", open_closed(0.0, 20.0),
             "height of the lift figure (two panels: spacing, then packing fraction)"));
  // --- figures 5-9 (the stresses of the first stress_fields point; sigma* = sigma/(F_drag/(pi d)))
  s.add(real("fig5.height", 2.6, "in", open_closed(0.0, 20.0), "Fig. 5 height"));
  s.add(real("fig6.height", 2.4, "in", open_closed(0.0, 20.0), "Fig. 6 height"));
  s.add(real("fig7.width", 5.0, "in", open_closed(0.0, 20.0),
             "Fig. 7 width (two columns of panels and a colour bar per row)"));
  s.add(real("fig7.half_size", 25.0, "d", open_closed(0.0, 1e3),
             "Fig. 7 panels show |x|, |y| <= this around the pair (true aspect ratio)"));
  s.add(real_list("fig7.levels_xx", {5.0e-2, 2.0e-3}, "1", closed(-1e6, 1e6), 0,
                  "Fig. 7(a) contour levels of sigma*_xx (solid, dashed, dotted, dash-dot)"));
  s.add(real_list("fig7.levels_xy", {3.0e-2, 1.0e-4, -1.0e-4, -3.0e-2}, "1", closed(-1e6, 1e6), 0,
                  "Fig. 7(b) contour levels of sigma*_xy (solid, dashed, dotted, dash-dot)"));
  s.add(
      real("fig7.vmax_xx", 0.0, "1", closed(0.0, 1e6),
           "Fig. 7(a) colour scale -vmax..vmax of sigma*_xx; 0: 99th percentile of |simulation|"));
  s.add(real("fig7.vmax_xy", 0.0, "1", closed(0.0, 1e6),
             "Fig. 7(b) colour scale of sigma*_xy; 0: 99th percentile of |simulation|"));
  s.add(real("fig8.width", 4.2, "in", open_closed(0.0, 20.0),
             "Fig. 8 width (one panel and its colour bar)"));
  s.add(real("fig8.half_size", 25.0, "d", open_closed(0.0, 1e3), "Fig. 8 shows |x|, |y| <= this"));
  s.add(real_list("fig8.levels", {3.0e-2, 1.0e-4, -1.0e-4, -3.0e-2}, "1", closed(-1e6, 1e6), 0,
                  "Fig. 8 contour levels of sigma*_xy (solid, dashed, dotted, dash-dot)"));
  s.add(real("fig8.vmax", 0.0, "1", closed(0.0, 1e6),
             "Fig. 8 colour scale; 0: that of Fig. 7(b) (the simulation's sigma*_xy)"));
  s.add(real("fig9.height", 2.4, "in", open_closed(0.0, 20.0), "Fig. 9 height"));
  s.add(choice("fig9.angle", "polar", {"polar", "bipolar"},
               "Fig. 9 abscissa: polar angle around the upper intruder's centre, or vartheta"));
  // --- execution (never part of an artifact key: results do not depend on it)
  s.add(integer("run.threads", 1, "1", closed(1, 256),
                "threads per simulation (results are bit-identical for any value)"));
  // --- SLURM resources of the stages that run as jobs (--executor slurm;
  // never part of an artifact key). Defaults are about 5-10x the longest
  // task of the paper profile measured on one core (docs/cluster.md).
  struct JobDefaults {
    const char* stage;
    double minutes;
    const char* what;
  };
  for (const JobDefaults& j : {JobDefaults{"pack", 30.0, "a packing"},
                               JobDefaults{"equilibrate", 30.0, "an equilibration"},
                               JobDefaults{"drag", 120.0, "a drag run"},
                               JobDefaults{"yield", 720.0, "a yield search (all its probes)"},
                               JobDefaults{"stress", 60.0, "a stress measurement"},
                               JobDefaults{"contacts", 30.0, "a contact-network snapshot"},
                               JobDefaults{"frames", 60.0, "a movie's frames"}}) {
    const std::string p = std::string("slurm.") + j.stage + ".";
    s.add(real(p + "minutes", j.minutes, "min", open_closed(0.0, 525600.0),
               std::string("sbatch --time of the job of ") + j.what));
    s.add(integer(p + "mem_mb", 2048, "MiB", closed(16, 16777216),
                  std::string("sbatch --mem of the job of ") + j.what +
                      " (the paper profile peaks near 300 MiB)"));
    s.add(integer(p + "cpus", 0, "1", closed(0, 256),
                  std::string("sbatch --cpus-per-task and threads of the job of ") + j.what +
                      "; 0: run.threads"));
  }

  s.add_rule([](const io::Config& c) -> std::vector<std::string> {
    std::vector<std::string> p;
    const double lo = c.real("drag.min_time"), hi = c.real("drag.max_time");
    if (lo > hi)
      p.push_back(c.where("drag.min_time") + "drag.min_time = " + io::canonical_text(lo) +
                  " is above drag.max_time = " + io::canonical_text(hi) + " (set at " +
                  c.location("drag.max_time").str() +
                  "): a run cannot converge before it must end; allowed min_time <= max_time");
    const double samples = hi / c.real("drag.sample_interval");
    if (samples > 1e8)
      p.push_back(
          c.where("drag.max_time") + "drag.max_time = " + io::canonical_text(hi) +
          " with drag.sample_interval = " + io::canonical_text(c.real("drag.sample_interval")) +
          " (set at " + c.location("drag.sample_interval").str() + ") asks for " +
          io::canonical_text(samples) +
          " samples; allowed at most 1e8 (the series is held in memory)");
    return p;
  });
  s.add_rule([](const io::Config& c) -> std::vector<std::string> {
    std::vector<std::string> p;
    double D = c.real("scene.D"), Delta = c.real("scene.Delta");
    if (c.integer("scene.N_intruder") >= 2 && !(Delta > D))
      p.push_back(c.where("scene.Delta") + "scene.Delta = " + io::canonical_text(Delta) +
                  " is out of range: with " + std::to_string(c.integer("scene.N_intruder")) +
                  " intruders the allowed range is Delta > D = " + io::canonical_text(D) +
                  " (D set at " + c.location("scene.D").str() + "; intruders would overlap)");
    return p;
  });
  return s;
}

}  // namespace

const io::Schema& paper_schema() {
  static const io::Schema schema = build();
  return schema;
}

}  // namespace granudrag::model
