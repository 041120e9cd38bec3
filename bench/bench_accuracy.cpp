// Error against run time for each numerical knob of the pipeline
// (docs/accuracy.md). For every study it measures an error, the wall-clock
// seconds it cost and, where the DEM runs, the deterministic cost in
// particle-steps, and writes <out>/<study>.csv and a log-log PNG of error
// against wall seconds (the default setting circled, the observed order in
// the legend).
//
//   1 timestep     (a) RMS position difference after 6 t_c = 18.8 t0 of a
//                  small dense bed (260 disks, rotation, bottom friction)
//                  against a t_c/1600 reference, dt = t_c/10 ... t_c/400;
//                  the growth of a 1e-9 d perturbation over the same time
//                  says whether chaos has amplified the error yet.
//                  (b) small-small restitution against exp(-pi), averaged
//                  and worst over contact-onset phases (the driver of
//                  tests/dem/collision_util.h, rewritten without gtest).
//                  (c) V of the paper scene against dt (--scene-cache: the
//                  cache of configs/convergence.yaml).
//                  (d) F_Y against dt, t_c/10 ... t_c/400 (--yield-cache:
//                  the cache of configs/convergence-yield.yaml).
//   2 runlength    standard error of V from prefixes of the long drag time
//                  series in the cache (MSER-5 + Sokal, as the steady stage),
//                  wall time = the run's sidecar wall_seconds x prefix share.
//   3 coarsegrain  coarse-grained stress (analysis/coarse_grain.h) of the
//                  stress_fields drag final states: grid spacing (bilinear
//                  interpolation against a fine grid), kernel cut-off
//                  (against 6 w), averaging time (frames against a long
//                  average) and seeds (standard error of an n-seed mean).
//   4 airy         order n of the surface Fourier series (ring residual) and
//                  the Airy reconstruction with the Fourier input truncated
//                  to n < 8 (the 35-unknown fit is tied to n = 8).
//   5 yield        relative bracket width of each cached yield search after
//                  each probe against the cumulative wall time of the probes
//                  (their steady and drag sidecars, with their upstream).
//
// Studies 2-5 read a pipeline cache read-only (accuracy_util.h); a study
// whose artifacts are missing is reported and skipped.
//
//   bench_accuracy [quick] [--out DIR] [--cache DIR] [--scene-cache DIR]
//                  [--yield-cache DIR] [--only STUDY]
//     quick: fewer states, frames and phases (about a minute); the full
//     version stays under ten minutes on one core. Defaults: --out
//     out/accuracy, --cache cache (relative to the working directory).
//
// Units: d = 1, m = 1, k_n = 1, t0 = sqrt(m/k_n); stresses in k_n.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "accuracy_util.h"
#include "analysis/airy_fit.h"
#include "analysis/airy_fourier.h"
#include "analysis/airy_stress.h"
#include "analysis/bipolar.h"
#include "analysis/coarse_grain.h"
#include "analysis/steady.h"
#include "dem/collision.h"
#include "dem/dem.h"
#include "dem/rng.h"
#include "model/parameters.h"
#include "pipeline/dem_bridge.h"

namespace fs = std::filesystem;
using namespace granudrag;
using bench::CacheReader;
using bench::CsvTable;
using bench::fmt;
using bench::observed_order;
using bench::PlotSeries;
using bench::WallTimer;

namespace {

struct Options {
  bool quick = false;
  fs::path out = "out/accuracy";
  fs::path cache = "cache";
  std::string only;      // run one study ("" = all)
  fs::path scene_cache;  // cache of configs/convergence.yaml (study 1c; "" = skipped)
  fs::path yield_cache;  // cache of configs/convergence-yield.yaml (study 1d; "" = skipped)
};

std::string order_text(double p) {
  return std::isfinite(p) ? fmt(p, 2) : "n/a";
}

// ------------------------------------------------------------ 1. time step

// The small dense bed of study 1a: 20 d x 20 d, periodic in x, bumpy walls,
// 130 + 130 mobile disks (phi = 0.79), no intruder.
dem::Scene small_bed_scene() {
  dem::Scene s;
  s.lx = 20.0;
  s.ly = 20.0;
  s.n_small = 130;
  s.n_large = 130;
  s.walls = true;
  s.n_intruders = 0;
  return s;
}

// RMS over the mobile disks of the minimum-image position difference, d.
double rms_position_difference(const dem::State& a, const dem::State& b) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.kind[i] != static_cast<std::int32_t>(dem::Kind::Mobile)) continue;
    double dx = a.x[i] - b.x[i];
    dx -= a.lx * std::round(dx / a.lx);
    const double dy = a.y[i] - b.y[i];
    sum += dx * dx + dy * dy;
    ++n;
  }
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

struct Trajectory {
  std::vector<dem::State> checkpoints;  // after each checkpoint
  double wall_s = 0.0;
  double particle_steps = 0.0;
  bool stable = true;
};

// Runs the bed from `start` with dt = t_c / steps_per_tc and keeps the states
// after each of `checkpoints_tc` (multiples of t_c).
Trajectory run_bed(const dem::Scene& scene, const dem::State& start, double tc, int steps_per_tc,
                   const std::vector<int>& checkpoints_tc) {
  dem::DynamicsParams p;
  p.rotation = true;
  p.dt = tc / steps_per_tc;
  Trajectory t;
  WallTimer timer;
  try {
    dem::Simulation sim(scene, p, start);
    int done_tc = 0;
    for (int c : checkpoints_tc) {
      sim.run(static_cast<std::int64_t>(c - done_tc) * steps_per_tc);
      done_tc = c;
      t.checkpoints.push_back(sim.state());
    }
  } catch (const std::exception& e) {
    std::printf("  dt = t_c/%d: %s\n", steps_per_tc, e.what());
    t.stable = false;
  }
  t.wall_s = timer.seconds();
  t.particle_steps = static_cast<double>(start.size()) * checkpoints_tc.back() * steps_per_tc;
  return t;
}

// Head-on small-small collision at relative speed v0 after a free flight
// `gap` (d), the engine's own driver (dem/collision.h).
double restitution_of_collision(double dt, double gap, double v0, std::int64_t& steps_out) {
  dem::DynamicsParams p;
  p.bottom_friction = dem::BottomFriction::Off;
  p.dt = dt;
  const dem::CollisionSetup s = dem::small_small_head_on(gap, v0);
  const dem::CollisionOutcome o = dem::run_collision(s.scene, p, s.state, 0, 1);
  if (!o.ended) throw std::runtime_error("collision did not end");
  steps_out += o.steps;
  return o.e_n;
}

void study_timestep(const Options& o) {
  std::printf("== 1 time step\n");
  const dem::Scene scene = small_bed_scene();
  const dem::ContactParams contact;
  const double tc = dem::shortest_collision_time(scene, contact);
  const int default_k = static_cast<int>(dem::kStepsPerCollision);

  // (a) Trajectory of a shaken dense bed.
  dem::PackParams pp;
  const dem::PackResult packed = dem::pack(scene, pp, 11);
  dem::State start = packed.state;
  const double v_shake = 0.05;  // d/t0, uniform in [-v, v] per component
  for (std::size_t i = 0; i < start.size(); ++i) {
    if (start.kind[i] != static_cast<std::int32_t>(dem::Kind::Mobile)) continue;
    auto u = [&](std::uint64_t salt) {
      return static_cast<double>(dem::splitmix64(1000003ull * i + salt) >> 11) * 0x1.0p-53;
    };
    start.vx[i] = v_shake * (2.0 * u(1) - 1.0);
    start.vy[i] = v_shake * (2.0 * u(2) - 1.0);
  }
  const std::vector<int> checkpoints = {2, 4, 6};  // t_c
  const int ref_k = 1600;
  std::printf(
      "  bed: %zu particles, phi = %.3f, t_c = %.4f t0, T = %d t_c = %.2f t0, reference t_c/%d\n",
      start.size(), packed.phi, tc, checkpoints.back(), checkpoints.back() * tc, ref_k);
  const Trajectory ref = run_bed(scene, start, tc, ref_k, checkpoints);
  // Chaos check: the same reference run from a start moved by 1e-9 d.
  dem::State nudged = start;
  const double nudge = 1e-9;  // d
  for (std::size_t i = 0; i < nudged.size(); ++i)
    if (nudged.kind[i] == static_cast<std::int32_t>(dem::Kind::Mobile))
      nudged.x[i] += nudge * ((dem::splitmix64(7ull * i + 3) & 1) ? 1.0 : -1.0);
  const Trajectory twin = run_bed(scene, nudged, tc, ref_k, checkpoints);
  std::vector<double> growth;
  for (std::size_t c = 0; c < checkpoints.size(); ++c)
    growth.push_back(rms_position_difference(twin.checkpoints[c], ref.checkpoints[c]) / nudge);
  std::printf("  chaos check: a 1e-9 d perturbation grows by %s, %s, %s after 2, 4, 6 t_c\n",
              fmt(growth[0]).c_str(), fmt(growth[1]).c_str(), fmt(growth[2]).c_str());

  const std::vector<int> ks = {10, 25, 50, 100, 200, 400};
  CsvTable traj({"dt_over_tc", "dt_t0", "rms_error_2tc_d", "rms_error_4tc_d", "rms_error_6tc_d",
                 "wall_s", "particle_steps", "default", "perturbation_growth_6tc"});
  std::vector<double> dts, err_end, wall_a, err_2tc, err_4tc;
  PlotSeries sa;
  const int timing_repeats = 3;  // wall time = best of three identical (deterministic) runs
  for (int k : ks) {
    Trajectory t = run_bed(scene, start, tc, k, checkpoints);
    for (int r = 1; r < timing_repeats; ++r)
      t.wall_s = std::min(t.wall_s, run_bed(scene, start, tc, k, checkpoints).wall_s);
    std::vector<double> e(3, std::nan(""));
    if (t.stable)
      for (std::size_t c = 0; c < 3; ++c)
        e[c] = rms_position_difference(t.checkpoints[c], ref.checkpoints[c]);
    traj.row({CsvTable::num(1.0 / k), CsvTable::num(tc / k), CsvTable::num(e[0]),
              CsvTable::num(e[1]), CsvTable::num(e[2]), CsvTable::num(t.wall_s),
              CsvTable::num(t.particle_steps), k == default_k ? "1" : "0",
              CsvTable::num(growth[2])});
    std::printf(
        "  (a) dt = t_c/%-4d RMS error %s / %s / %s d at 2/4/6 t_c, %.3f s, %.3g particle-steps\n",
        k, fmt(e[0]).c_str(), fmt(e[1]).c_str(), fmt(e[2]).c_str(), t.wall_s, t.particle_steps);
    dts.push_back(tc / k);
    err_2tc.push_back(e[0]);
    err_4tc.push_back(e[1]);
    err_end.push_back(e[2]);
    wall_a.push_back(t.wall_s);
    if (k == default_k) sa.default_index = static_cast<int>(sa.cost.size());
    sa.cost.push_back(t.wall_s);
    sa.error.push_back(e[2]);
  }
  // Orders from the stable points at and below t_c/25 (t_c/10 sits at 94% of
  // the tangential dashpot bound).
  auto fine = [&](const std::vector<double>& v) {
    return std::vector<double>(v.begin() + 1, v.end());
  };
  const double p_a = observed_order(fine(dts), fine(err_end));
  std::printf(
      "  (a) observed order in dt: %s at 2 t_c, %s at 4 t_c, %s at 6 t_c (t_c/25 ... t_c/400)\n",
      order_text(observed_order(fine(dts), fine(err_2tc))).c_str(),
      order_text(observed_order(fine(dts), fine(err_4tc))).c_str(), order_text(p_a).c_str());
  traj.write(o.out / "timestep_trajectory.csv");

  // (b) Restitution, phase-averaged. At dt = t_c/k exactly a collision lasts
  // a whole number of steps, so the separation phase repeats the onset phase
  // and their errors partly cancel; the detuned steps t_c/(k + 0.382) (as in
  // tests/dem/test_collisions.cpp) show the generic behaviour.
  const int phases = o.quick ? 8 : 16;
  const double v0 = 0.1;  // d/t0
  const double exact = dem::restitution_coefficient(contact.kn, contact.eta_n, 0.5);
  CsvTable rest({"steps_per_tc", "dt_t0", "mean_rel_error", "worst_rel_error", "wall_s",
                 "particle_steps", "default", "phases"});
  PlotSeries sb_worst, sb_detuned, sb_mean;
  std::vector<double> worst_v, mean_v, dt_detuned, worst_detuned, mean_detuned;
  for (int k : ks)
    for (double detune : {0.0, 0.382}) {
      const double dt = tc / (k + detune);
      std::int64_t steps = 0;
      double mean = 0.0, worst = 0.0, wall = INFINITY;
      for (int r = 0; r < timing_repeats; ++r) {
        WallTimer timer;
        steps = 0;
        mean = worst = 0.0;
        for (int ph = 0; ph < phases; ++ph) {
          const double gap = (2.0 + (ph + 0.5) / phases) * v0 * dt;
          const double e = restitution_of_collision(dt, gap, v0, steps);
          mean += (e / exact - 1.0) / phases;
          worst = std::max(worst, std::fabs(e / exact - 1.0));
        }
        wall = std::min(wall, timer.seconds());
      }
      const bool is_default = k == default_k && detune == 0.0;
      rest.row({CsvTable::num(k + detune), CsvTable::num(dt), CsvTable::num(mean),
                CsvTable::num(worst), CsvTable::num(wall),
                CsvTable::num(2.0 * static_cast<double>(steps)), is_default ? "1" : "0",
                std::to_string(phases)});
      std::printf(
          "  (b) dt = t_c/%-7.3f e_n/exp(-pi) - 1: mean %+.4f, worst %.4f over %d phases, %.4f s\n",
          k + detune, mean, worst, phases, wall);
      if (detune == 0.0) {
        if (is_default) sb_worst.default_index = static_cast<int>(sb_worst.cost.size());
        sb_worst.cost.push_back(wall);
        sb_worst.error.push_back(worst);
        worst_v.push_back(worst);
        mean_v.push_back(std::fabs(mean));
      } else {
        if (k == default_k)
          sb_detuned.default_index = sb_mean.default_index =
              static_cast<int>(sb_detuned.cost.size());
        sb_detuned.cost.push_back(wall);
        sb_detuned.error.push_back(worst);
        sb_mean.cost.push_back(wall);
        sb_mean.error.push_back(std::fabs(mean));
        dt_detuned.push_back(dt);
        worst_detuned.push_back(worst);
        mean_detuned.push_back(std::fabs(mean));
      }
    }
  rest.write(o.out / "timestep_restitution.csv");
  const double p_worst = observed_order(dts, worst_v);
  const double p_detuned = observed_order(dt_detuned, worst_detuned);
  const double p_mean = observed_order(dt_detuned, mean_detuned);
  std::printf(
      "  (b) observed order in dt, worst phase: %s at t_c/k, %s at t_c/(k + 0.382); |phase mean| "
      "at "
      "t_c/(k + 0.382): %s\n",
      order_text(p_worst).c_str(), order_text(p_detuned).c_str(), order_text(p_mean).c_str());
  std::printf("  efficiency: (a) error ~ wall^%s\n",
              order_text(observed_order(fine(wall_a), fine(err_end))).c_str());

  sa.label = "(a) bed RMS position error at 6 t_c (d), order " + order_text(p_a) + " in dt";
  sb_worst.label = "(b) |e_n/e^{-\\pi} - 1|, worst phase, dt = t_c/k: order " + order_text(p_worst);
  sb_detuned.label = "(b) same, dt = t_c/(k + 0.382): order " + order_text(p_detuned);
  sb_mean.label = "(b) |phase mean|, dt = t_c/(k + 0.382): order " + order_text(p_mean);
  bench::plot_error_against_cost(
      o.out / "timestep.png",
      "Time step t_c/10 ... t_c/400 (default t_c/50): error against run time", "wall time (s)",
      "error", {sa, sb_worst, sb_detuned, sb_mean});
}

// (c) The paper scene's V against dt, from the drag runs of
// configs/convergence.yaml (dt_convergence: F = 0.05, exactly 1000 t0 at
// t_c/25, t_c/50, t_c/100) in their own cache: V as the steady stage gets it
// (MSER-5 cut, Sokal error) and V over the fixed window 500 ... 1000 t0, so
// that every time step is averaged over the same stretch of the transient.
// One form of study 1c: the drag runs of exactly `run_length` t0 at F = 0.05,
// V from the steady stage's estimate and over [window_start, run_length].
// With `plot`, the error of the window V against the finest dt's, against
// the run's wall time, as <out>/<name>.png.
void timestep_scene_runs(const CacheReader& cache, const Options& o, double run_length,
                         double window_start, const std::string& name, bool plot) {
  struct Row {
    double tc_fraction, dt, V, se, transient, Vw, sew, wall, psteps;
  };
  std::vector<Row> rows;
  for (const auto& path : cache.artifacts("drag")) {
    const auto m = CacheReader::json_attribute(path, "granudrag_manifest");
    if (!m.is_object() || !m.contains("params")) continue;
    const auto& p = m["params"];
    if (p.value("drag.max_time", 0.0) != run_length || p.value("drag.force", 0.0) != 0.05) continue;
    const auto d = CacheReader::load(path);
    if (!d) continue;
    const double sample_dt = d->scalar("sample_dt"), dt = d->scalar("dt");
    const auto& shape = d->dataset("intruder_x").shape;
    const std::size_t n = shape.at(0), k = shape.at(1);
    std::vector<double> lead(n);
    for (std::size_t i = 0; i < n; ++i) lead[i] = d->f64("intruder_x")[i * k];
    const std::vector<double> v = analysis::velocity_from_positions(lead, sample_dt);
    const analysis::SteadyEstimate est = analysis::estimate_steady(v);
    const auto i0 = static_cast<std::size_t>(std::llround(window_start / sample_dt));
    const analysis::MeanEstimate w = analysis::estimate_mean(
        std::span<const double>(v.data() + std::min(i0, v.size() - 2), v.data() + v.size()));
    const double particles = static_cast<double>(d->f64("final_state/x").size());
    rows.push_back({p.value("integration.tc_fraction", 0.0), dt, est.mean.mean, est.mean.std_error,
                    static_cast<double>(est.truncation.start) * sample_dt, w.mean, w.std_error,
                    cache.wall_seconds("drag", path.stem().string()),
                    particles * static_cast<double>(n - 1) * sample_dt / dt});
  }
  if (rows.empty()) return;
  std::sort(rows.begin(), rows.end(),
            [](const Row& a, const Row& b) { return a.tc_fraction > b.tc_fraction; });
  const std::string window = fmt(window_start, 5) + ".." + fmt(run_length, 5) + " t0";
  CsvTable t({"tc_fraction", "dt_t0", "V_steady", "V_steady_error", "transient_t0",
              "window_start_t0", "window_end_t0", "V_window", "V_window_error", "drag_wall_s",
              "particle_steps"});
  for (const Row& r : rows) {
    t.row({CsvTable::num(r.tc_fraction), CsvTable::num(r.dt), CsvTable::num(r.V),
           CsvTable::num(r.se), CsvTable::num(r.transient), CsvTable::num(window_start),
           CsvTable::num(run_length), CsvTable::num(r.Vw), CsvTable::num(r.sew),
           CsvTable::num(r.wall), CsvTable::num(r.psteps)});
    std::printf(
        "  (c) %.0f t0 runs, dt = t_c/%.0f: V = %.5f +- %.5f (steady stage, cut %.0f t0), V(%s) = "
        "%.5f +- %.5f, drag %.1f s, %.3g particle-steps\n",
        run_length, 1.0 / r.tc_fraction, r.V, r.se, r.transient, window.c_str(), r.Vw, r.sew,
        r.wall, r.psteps);
  }
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double diff = rows[i].Vw - rows[i - 1].Vw;
    const double sd = std::hypot(rows[i].sew, rows[i - 1].sew);
    std::printf("  (c) V(t_c/%.0f) - V(t_c/%.0f) = %+.5f = %.1f combined standard errors\n",
                1.0 / rows[i].tc_fraction, 1.0 / rows[i - 1].tc_fraction, diff, diff / sd);
  }
  t.write(o.out / (name + ".csv"));
  if (!plot || rows.size() < 2) return;
  const Row& ref = rows.back();
  PlotSeries err, stat;
  err.label = "|V(dt) - V(t_c/" + fmt(1.0 / ref.tc_fraction, 3) + ")| / V, V over " + window;
  stat.label = "combined standard error of that difference / V";
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    err.cost.push_back(rows[i].wall);
    err.error.push_back(std::fabs(rows[i].Vw - ref.Vw) / ref.Vw);
    stat.cost.push_back(rows[i].wall);
    stat.error.push_back(std::hypot(rows[i].sew, ref.sew) / ref.Vw);
    if (std::fabs(1.0 / rows[i].tc_fraction - 50.0) < 0.5) {
      err.default_index = static_cast<int>(err.cost.size()) - 1;
    }
  }
  bench::plot_error_against_cost(
      o.out / (name + ".png"), "Steady V of the paper scene (F = 0.05) against the time step",
      "wall time of the drag run (s)", "relative difference of V", {err, stat});
}

void study_timestep_scene(const Options& o) {
  if (o.scene_cache.empty()) {
    std::printf(
        "  (c) paper scene: run configs/convergence.yaml and pass its cache with --scene-cache\n");
    return;
  }
  const CacheReader cache(o.scene_cache);
  timestep_scene_runs(cache, o, 1000.0, 500.0, "timestep_scene", false);
  timestep_scene_runs(cache, o, 16000.0, 8000.0, "timestep_scene_long", true);
}

// ----------------------------------------------------------- 2. run length

void study_runlength(const Options& o, const CacheReader& cache) {
  std::printf("== 2 run length\n");
  struct Run {
    fs::path path;
    std::string task;
    double duration = 0.0;
    double v_final = 0.0;  // V_running of the drag summary, d/t0
  };
  std::vector<Run> runs;
  for (const auto& path : cache.artifacts("drag")) {
    const auto summary = CacheReader::json_attribute(path, "granudrag_summary");
    if (!summary.is_object() || !summary.contains("duration")) continue;
    const std::string stop = summary.value("stop_reason", "");
    const double duration = summary["duration"].get<double>();
    if (stop == "stuck" || duration < 7999.0) continue;
    const double v_final = summary.value("V_running", 0.0);
    const auto attrs = CacheReader::attributes(path);
    const std::string task = attrs.count("granudrag_task") ? attrs.at("granudrag_task") : "?";
    bool duplicate = false;  // the same run stored under two stage versions
    for (const Run& r : runs)
      duplicate = duplicate || (r.task == task && std::fabs(r.duration - duration) < 1.0);
    if (!duplicate) runs.push_back({path, task, duration, v_final});
  }
  // The runs of at least 16000 t0 when there are three or more, else those of
  // at least 8000 t0; the fastest (the most clearly flowing) first.
  const auto long_runs =
      std::count_if(runs.begin(), runs.end(), [](const Run& r) { return r.duration >= 15999.0; });
  if (long_runs >= 3)
    runs.erase(
        std::remove_if(runs.begin(), runs.end(), [](const Run& r) { return r.duration < 15999.0; }),
        runs.end());
  if (runs.empty()) {
    std::printf("  no moving drag run of >= 8000 t0 in %s: skipped\n", cache.root().c_str());
    return;
  }
  std::stable_sort(runs.begin(), runs.end(),
                   [](const Run& a, const Run& b) { return a.v_final > b.v_final; });
  if (o.quick && runs.size() > 2) runs.resize(2);
  CsvTable table({"task", "prefix_t0", "V", "V_error", "rel_error", "transient_t0", "reliable",
                  "wall_s", "particle_steps", "abs_diff_from_longest", "full_run_cut_t0",
                  "V_error_with_full_run_cut"});
  std::vector<PlotSeries> series;
  for (const Run& r : runs) {
    const auto data = CacheReader::load(r.path);
    if (!data) continue;
    const std::string key = r.path.stem().string();
    const double wall = cache.wall_seconds("drag", key);
    const double sample_dt = data->scalar("sample_dt");
    const double dt = data->scalar("dt");
    const auto& shape = data->dataset("intruder_x").shape;
    const std::size_t n = shape.at(0), k = shape.at(1);
    const auto& xs = data->f64("intruder_x");
    const double particles = data->has("final_state/x")
                                 ? static_cast<double>(data->f64("final_state/x").size())
                                 : 4002.0;
    std::vector<double> lead(n);
    for (std::size_t i = 0; i < n; ++i) lead[i] = xs[i * k];
    // Prefixes up to the run's length (a run stopped at max_time ends a few
    // samples short of it: its whole series stands for the last prefix).
    const double length = static_cast<double>(n - 1) * sample_dt;
    std::vector<double> prefixes;
    for (double T : {1000.0, 2000.0, 4000.0, 8000.0, 16000.0, 32000.0})
      if (T <= 1.01 * length) prefixes.push_back(std::min(T, length));
    struct Point {
      double T, V, se, transient, wall, psteps;
      bool reliable;
      double se_fixed_cut;  // se of the mean over [cut, T] with the full run's cut, d/t0
    };
    std::vector<Point> pts;
    // The transient cut of the whole run, held fixed: the error of the mean
    // over [cut, T] separates the statistics from the transient detection.
    const std::vector<double> v_all = analysis::velocity_from_positions(lead, sample_dt);
    const std::size_t cut = analysis::estimate_steady(v_all).truncation.start;
    for (double T : prefixes) {
      const auto m = static_cast<std::size_t>(std::llround(T / sample_dt)) + 1;
      std::vector<double> head(lead.begin(),
                               lead.begin() + static_cast<std::ptrdiff_t>(std::min(m, n)));
      const std::vector<double> v = analysis::velocity_from_positions(head, sample_dt);
      const analysis::SteadyEstimate est = analysis::estimate_steady(v);
      const double frac = T / ((n - 1) * sample_dt);
      double se_fixed = std::nan("");
      if (v.size() > cut + 100)
        se_fixed =
            analysis::estimate_mean(std::span<const double>(v.data() + cut, v.data() + v.size()))
                .std_error;
      pts.push_back({T, est.mean.mean, est.mean.std_error,
                     static_cast<double>(est.truncation.start) * sample_dt, wall * frac,
                     particles * T / dt, est.mean.reliable, se_fixed});
    }
    PlotSeries s;
    std::vector<double> Ts, ses, production, se_fixed;
    const double cut_t = static_cast<double>(cut) * sample_dt;
    for (const Point& p : pts) {
      table.row({r.task, CsvTable::num(p.T), CsvTable::num(p.V), CsvTable::num(p.se),
                 CsvTable::num(p.se / p.V), CsvTable::num(p.transient), p.reliable ? "1" : "0",
                 CsvTable::num(p.wall), CsvTable::num(p.psteps),
                 CsvTable::num(std::fabs(p.V - pts.back().V)), CsvTable::num(cut_t),
                 CsvTable::num(p.se_fixed_cut)});
      if (std::isfinite(p.se_fixed_cut)) {
        production.push_back(p.T - cut_t);
        se_fixed.push_back(p.se_fixed_cut);
      }
      if (p.T >= 4000) {
        Ts.push_back(p.T);
        ses.push_back(p.se);
      }
      if (std::fabs(p.T - 8000.0) < 100.0) s.default_index = static_cast<int>(s.cost.size());
      s.cost.push_back(p.wall);
      s.error.push_back(p.se / p.V);
    }
    const double order = observed_order(Ts, ses);
    std::string line;
    for (const Point& p : pts)
      line += " " + fmt(p.T, 5) + ": " + fmt(100.0 * p.se / p.V, 2) + "%" + (p.reliable ? "" : "*");
    const double order_fixed = observed_order(production, se_fixed);
    std::printf(
        "  %s V = %.4f, wall %.0f s; se(V)/V at T (t0) =%s; se ~ T^%s (T >= 4000); with the cut "
        "fixed at "
        "%.0f t0: se ~ (T - cut)^%s\n",
        r.task.c_str(), pts.back().V, wall, line.c_str(), order_text(order).c_str(), cut_t,
        order_text(order_fixed).c_str());
    const auto m = CacheReader::json_attribute(r.path, "granudrag_manifest");
    const auto params =
        m.is_object() && m.contains("params") ? m["params"] : nlohmann::json::object();
    const double n_intruders = params.value("scene.N_intruder", 2.0);
    std::string label = "F = " + fmt(data->scalar("F_drag"), 3) +
                        ", \\Delta = " + fmt(params.value("scene.Delta", 20.0), 3) +
                        "d, \\mu_b = " + fmt(params.value("bottom.mu_b", 0.2), 2);
    if (n_intruders != 2.0) label += ", " + fmt(n_intruders, 1) + " intruders";
    s.label = label + ": order " + order_text(order) + " in T (T \\geq 4000)";
    // The six fastest two-intruder runs are drawn; every run is in the table.
    if (series.size() < 6 && n_intruders == 2.0) series.push_back(s);
  }
  std::printf(
      "  (* = the Sokal window did not converge or N_eff < 10: that error bar is not reliable)\n");
  table.write(o.out / "runlength.csv");
  bench::plot_error_against_cost(
      o.out / "runlength.png",
      "Run length: se(V)/V of run prefixes (marked: 8000 t_0, the paper's min\\_time)",
      "wall time (s, share of the run's sidecar)", "se(V) / V", series);
}

// --------------------------------------------------- 3. coarse-grained stress

double wrap_x(double x, double lx) {
  return x - lx * std::floor((x + 0.5 * lx) / lx);
}

// One frame in the form the stress stage feeds to the coarse-grainer: x
// shifted so the upper intruder sits at x = 0, intruder contacts integrated
// only from the disk centre to the contact point (pipeline/stages/stress.cpp).
struct Frame {
  std::vector<double> px, py;
  std::vector<analysis::Contact> contacts;
  dem::State state;
  analysis::ParticleArrays arrays() const { return {px, py, state.vx, state.vy, state.mass}; }
};

Frame frame_of(const dem::Simulation& sim) {
  Frame f;
  f.state = sim.state();
  const dem::State& st = f.state;
  const std::size_t n = st.size();
  const double shift = st.x[n - 1];
  f.px.resize(n);
  f.py = st.y;
  for (std::size_t i = 0; i < n; ++i) f.px[i] = wrap_x(st.x[i] - shift, st.lx);
  f.contacts = pipeline::coarse_grain_contacts(st, sim.contacts(), true);
  return f;
}

// The fit stage's comparison region (analysis::comparison_region) with the
// schema's fit.region_half_size and fit.surface_band.
double schema_real(const std::string& key) {
  return std::get<double>(model::paper_schema().find(key)->default_value);
}
std::vector<int> region_mask(const analysis::Grid2D& g, double Delta, double D) {
  return analysis::comparison_region(g, analysis::Bipolar(Delta, D),
                                     schema_real("fit.region_half_size"),
                                     schema_real("fit.surface_band"));
}
using analysis::relative_l2;
using analysis::stress_grid;

struct StressComponents {
  std::vector<double> xx, xy, yy;  // symmetric total stress per node, k_n
};

StressComponents components(const analysis::CoarseGrainedField& f) {
  StressComponents s;
  for (std::size_t k = 0; k < f.points.size(); ++k) {
    const analysis::CartesianStress t = f.total(k);
    s.xx.push_back(t.xx);
    s.xy.push_back(t.xy);
    s.yy.push_back(t.yy);
  }
  return s;
}

// Bilinear interpolation of a grid field at (x, y), periodic in x (the grid spans the width).
double bilinear(const analysis::Grid2D& g, const std::vector<double>& v, double x, double y) {
  double u = (x - g.x0) / g.hx;
  u -= g.nx * std::floor(u / g.nx);
  const int i0 = static_cast<int>(std::floor(u)) % g.nx, i1 = (i0 + 1) % g.nx;
  const double fu = u - std::floor(u);
  const double w = (y - g.y0) / g.hy;
  const int j0 = std::clamp(static_cast<int>(std::floor(w)), 0, g.ny - 2);
  const double fw = w - j0;
  auto at = [&](int i, int j) { return v[static_cast<std::size_t>(j) * g.nx + i]; };
  return (1 - fu) * (1 - fw) * at(i0, j0) + fu * (1 - fw) * at(i1, j0) +
         (1 - fu) * fw * at(i0, j0 + 1) + fu * fw * at(i1, j0 + 1);
}

// The stress artifact of the stress_fields experiment: the cached one with
// the most seeds x frames.
std::optional<fs::path> find_stress_artifact(const CacheReader& cache) {
  std::optional<fs::path> best;
  double best_n = 0;
  for (const auto& path : cache.artifacts("stress")) {
    const auto s = CacheReader::json_attribute(path, "granudrag_manifest");
    if (!s.is_object() || !s.contains("params")) continue;
    const auto& p = s["params"];
    const double n = p.value("stress.seeds", 0.0) * p.value("stress.frames", 0.0);
    if (n > best_n) {
      best_n = n;
      best = path;
    }
  }
  return best;
}

// Scene and dynamics of a cached drag run, from its manifest and artifact.
struct DragSetup {
  dem::Scene scene;
  dem::DynamicsParams dyn;
  dem::State state;
};

DragSetup drag_setup(const io::ArtifactData& drag, const nlohmann::json& manifest) {
  DragSetup s;
  s.state = pipeline::get_state(drag, "final_state");
  const io::Config cfg = pipeline::config_of_manifest(manifest["params"], model::paper_schema());
  std::int64_t n_small = 0, n_large = 0;
  for (std::size_t i = 0; i < s.state.size(); ++i)
    if (s.state.kind[i] == static_cast<std::int32_t>(dem::Kind::Mobile))
      (s.state.species[i] == 0 ? n_small : n_large) += 1;
  s.scene = pipeline::scene_of_config(cfg, s.state.lx, s.state.ly, n_small, n_large);
  s.dyn = pipeline::dynamics_of_config(cfg, s.scene, drag.scalar("F_drag"));
  s.dyn.dt = drag.scalar("dt");  // as the run took it
  return s;
}

void study_coarsegrain(const Options& o, const CacheReader& cache) {
  std::printf("== 3 coarse-grained stress\n");
  const auto stress_path = find_stress_artifact(cache);
  if (!stress_path) {
    std::printf("  no stress artifact in %s: skipped\n", cache.root().c_str());
    return;
  }
  const auto stress = CacheReader::load(*stress_path);
  const auto manifest = CacheReader::json_attribute(*stress_path, "granudrag_manifest");
  if (!stress) return;
  const double Delta = stress->scalar("Delta"), D = stress->scalar("D");
  std::vector<std::string> seed_keys;
  for (int s = 0;; ++s) {
    const std::string name = "drag_seed" + std::to_string(s);
    if (!manifest["upstream"].contains(name)) break;
    seed_keys.push_back(manifest["upstream"][name].get<std::string>());
  }
  std::printf("  stress artifact %s: %zu seeds, F = %s\n", stress_path->filename().c_str(),
              seed_keys.size(), fmt(stress->scalar("F_drag")).c_str());
  analysis::CoarseGrainParams cp;  // paper: w = 2 d, cut-off 4 w, fluctuation kinetic part
  const double default_h = 1.0, default_cutoff = cp.cutoff;
  std::vector<PlotSeries> series;

  // States: the final states of the first seeds' drag runs.
  const std::size_t n_states = std::min<std::size_t>(seed_keys.size(), o.quick ? 1 : 3);
  std::vector<DragSetup> setups;
  for (std::size_t s = 0; s < n_states; ++s) {
    const fs::path p = cache.artifact("drag", seed_keys[s]);
    const auto drag = CacheReader::load(p);
    if (!drag) continue;
    setups.push_back(drag_setup(*drag, CacheReader::json_attribute(p, "granudrag_manifest")));
  }
  if (setups.empty()) {
    std::printf("  seed drag artifacts missing: skipped\n");
    return;
  }
  std::vector<Frame> frames;
  for (const DragSetup& s : setups) {
    dem::Simulation sim(s.scene, s.dyn, s.state);
    sim.run(1);
    frames.push_back(frame_of(sim));
  }
  const double lx = setups[0].scene.lx, ly = setups[0].scene.ly;
  cp.Lx = lx;

  // (a) Grid spacing: bilinear interpolation of the field on a grid of
  // spacing h at the nodes of a fine reference grid.
  {
    const double ref_h = o.quick ? 0.5 : 0.25;
    const std::vector<double> hs = {0.5, 1.0, 2.0, 4.0};
    const double rc = cp.cutoff * cp.w;
    CsvTable t({"grid_spacing_d", "nodes", "rel_l2_error", "wall_s_per_frame",
                "reference_spacing_d", "default"});
    std::vector<StressComponents> ref;
    const analysis::Grid2D gref = stress_grid(lx, ly, ref_h, rc);
    WallTimer tref;
    for (const Frame& f : frames) {
      auto cg = analysis::CoarseGrainer::on_grid(gref, cp);
      cg.add_frame(f.arrays(), f.contacts);
      ref.push_back(components(cg.mean()));
    }
    std::printf("  (a) reference grid h = %.2f d (%zu nodes): %.2f s per frame\n", ref_h,
                gref.size(), tref.seconds() / frames.size());
    const std::vector<int> mask = region_mask(gref, Delta, D);
    PlotSeries s;
    std::vector<double> hv, ev;
    for (double h : hs) {
      if (h <= ref_h) continue;
      const analysis::Grid2D g = stress_grid(lx, ly, h, rc);
      double err2 = 0, wall = 0;
      for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        WallTimer timer;
        auto cg = analysis::CoarseGrainer::on_grid(g, cp);
        cg.add_frame(frames[fi].arrays(), frames[fi].contacts);
        const StressComponents c = components(cg.mean());
        wall += timer.seconds();
        StressComponents interp;
        for (int j = 0; j < gref.ny; ++j)
          for (int i = 0; i < gref.nx; ++i) {
            const double x = gref.x(i), y = gref.y(j);
            interp.xx.push_back(bilinear(g, c.xx, x, y));
            interp.xy.push_back(bilinear(g, c.xy, x, y));
            interp.yy.push_back(bilinear(g, c.yy, x, y));
          }
        const double e = relative_l2({&interp.xx, &interp.xy, &interp.yy},
                                     {&ref[fi].xx, &ref[fi].xy, &ref[fi].yy}, mask);
        err2 += e * e / frames.size();
      }
      wall /= frames.size();
      const double err = std::sqrt(err2);
      t.row({CsvTable::num(h), std::to_string(g.size()), CsvTable::num(err), CsvTable::num(wall),
             CsvTable::num(ref_h), h == default_h ? "1" : "0"});
      std::printf("  (a) h = %.2f d (%6zu nodes): interpolation error %.3g, %.3f s per frame\n", h,
                  g.size(), err, wall);
      if (h == default_h) s.default_index = static_cast<int>(s.cost.size());
      s.cost.push_back(wall);
      s.error.push_back(err);
      hv.push_back(h);
      ev.push_back(err);
    }
    t.write(o.out / "coarsegrain_grid.csv");
    const double p = observed_order(hv, ev);
    std::printf("  (a) observed order in h: %s\n", order_text(p).c_str());
    s.label = "grid spacing 0.5 ... 4 d: order " + order_text(p) + " in h";
    series.push_back(s);
  }

  // (b) Kernel cut-off against 6 w, on the default grid.
  {
    CsvTable t({"cutoff_over_w", "rel_l2_error", "wall_s_per_frame", "default"});
    auto field_at = [&](double cutoff, const Frame& f, double& wall) {
      analysis::CoarseGrainParams q = cp;
      q.cutoff = cutoff;
      const analysis::Grid2D g =
          stress_grid(lx, ly, default_h, 4.0 * cp.w);  // same nodes for every cut-off
      WallTimer timer;
      auto cg = analysis::CoarseGrainer::on_grid(g, q);
      cg.add_frame(f.arrays(), f.contacts);
      auto c = components(cg.mean());
      wall += timer.seconds();
      return c;
    };
    const analysis::Grid2D g = stress_grid(lx, ly, default_h, 4.0 * cp.w);
    const std::vector<int> mask = region_mask(g, Delta, D);
    std::vector<StressComponents> ref;
    double wall_ref = 0;
    for (const Frame& f : frames) ref.push_back(field_at(6.0, f, wall_ref));
    PlotSeries s;
    std::vector<double> cv, ev;
    for (double cutoff : {2.0, 2.5, 3.0, 4.0}) {
      double err2 = 0, wall = 0;
      for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        const StressComponents c = field_at(cutoff, frames[fi], wall);
        const double e =
            relative_l2({&c.xx, &c.xy, &c.yy}, {&ref[fi].xx, &ref[fi].xy, &ref[fi].yy}, mask);
        err2 += e * e / frames.size();
      }
      wall /= frames.size();
      const double err = std::sqrt(err2);
      t.row({CsvTable::num(cutoff), CsvTable::num(err), CsvTable::num(wall),
             cutoff == default_cutoff ? "1" : "0"});
      std::printf(
          "  (b) cut-off %.1f w: error %.3g against 6 w (exp(-c^2) = %.2g), %.3f s per frame\n",
          cutoff, err, std::exp(-cutoff * cutoff), wall);
      if (cutoff == default_cutoff) s.default_index = static_cast<int>(s.cost.size());
      s.cost.push_back(wall);
      s.error.push_back(err);
    }
    t.write(o.out / "coarsegrain_cutoff.csv");
    s.label = "kernel cut-off 2 ... 4 w (against 6 w)";
    series.push_back(s);
  }

  // (c) Averaging time: frames 50 t0 apart continued from one final state
  // with F_drag on (as the stress stage); the mean of the first k frames
  // against the mean of the last half of the frames (disjoint from them, so
  // the difference includes the reference's own error).
  {
    const int total_frames = o.quick ? 8 : 40;
    const double frame_interval = 50.0;  // t0, the paper profile's stress.frame_interval
    const DragSetup& s0 = setups[0];
    dem::Simulation sim(s0.scene, s0.dyn, s0.state);
    const auto steps = static_cast<std::int64_t>(std::llround(frame_interval / sim.dt()));
    const analysis::Grid2D g = stress_grid(lx, ly, default_h, cp.cutoff * cp.w);
    const std::vector<int> mask = region_mask(g, Delta, D);
    std::vector<StressComponents> per_frame;
    std::vector<double> wall_cum;
    double wall = 0;
    for (int f = 0; f < total_frames; ++f) {
      WallTimer timer;
      sim.run(steps);
      const Frame fr = frame_of(sim);
      auto cg = analysis::CoarseGrainer::on_grid(g, cp);
      cg.add_frame(fr.arrays(), fr.contacts);
      per_frame.push_back(components(cg.mean()));
      wall += timer.seconds();
      wall_cum.push_back(wall);
    }
    auto mean_of = [&](int first, int count) {
      StressComponents m;
      m.xx.assign(g.size(), 0.0);
      m.xy.assign(g.size(), 0.0);
      m.yy.assign(g.size(), 0.0);
      for (int f = first; f < first + count; ++f)
        for (std::size_t n = 0; n < g.size(); ++n) {
          m.xx[n] += per_frame[f].xx[n] / count;
          m.xy[n] += per_frame[f].xy[n] / count;
          m.yy[n] += per_frame[f].yy[n] / count;
        }
      return m;
    };
    const int half = total_frames / 2;
    const StressComponents ref = mean_of(half, half);
    CsvTable t({"frames", "averaging_time_t0", "rel_l2_difference", "wall_s", "particle_steps",
                "reference_frames"});
    PlotSeries s;
    std::vector<double> tv, ev;
    const int default_frames = 20;  // the paper profile's stress.frames
    for (int k : {1, 2, 4, 5, 10, 20}) {
      if (k > half || (k == 4 && !o.quick) || (k == 5 && o.quick)) continue;
      const StressComponents m = mean_of(0, k);
      const double err = relative_l2({&m.xx, &m.xy, &m.yy}, {&ref.xx, &ref.xy, &ref.yy}, mask);
      const double psteps = static_cast<double>(s0.state.size()) * static_cast<double>(steps) * k;
      t.row({std::to_string(k), CsvTable::num(k * frame_interval), CsvTable::num(err),
             CsvTable::num(wall_cum[k - 1]), CsvTable::num(psteps),
             std::to_string(half) + " (frames " + std::to_string(half + 1) + "-" +
                 std::to_string(total_frames) + ")"});
      std::printf(
          "  (c) %2d frames (%5.0f t0): difference %.3g from the mean of frames %d-%d, %.2f s\n", k,
          k * frame_interval, err, half + 1, total_frames, wall_cum[k - 1]);
      if (k == default_frames) s.default_index = static_cast<int>(s.cost.size());
      s.cost.push_back(wall_cum[k - 1]);
      s.error.push_back(err);
      tv.push_back(k);
      ev.push_back(err);
    }
    t.write(o.out / "coarsegrain_frames.csv");
    const double p = observed_order(tv, ev);
    s.label = "frames 1 ... " + std::to_string(half) + " (against the last " +
              std::to_string(half) + "): order " + order_text(p);
    series.push_back(s);
    std::printf("  (c) observed order in frames: %s\n", order_text(p).c_str());
  }

  // (d) Seeds: expected relative L2 error of an n-seed mean, from the spread
  // of the per-seed fields of the stress artifact.
  {
    const auto& sx = stress->f64("field/sigma_xx_seed");
    const auto& sxy = stress->f64("field/sigma_xy_seed");
    const auto& syx = stress->f64("field/sigma_yx_seed");
    const auto& sy = stress->f64("field/sigma_yy_seed");
    const auto& shape = stress->dataset("field/sigma_xx_seed").shape;
    const std::size_t ns = shape.at(0), ny = shape.at(1), nx = shape.at(2);
    const auto& gx = stress->f64("grid/x");
    const auto& gy = stress->f64("grid/y");
    analysis::Grid2D sg;
    sg.nx = static_cast<int>(nx);
    sg.ny = static_cast<int>(ny);
    sg.x0 = gx.front();
    sg.y0 = gy.front();
    sg.hx = nx > 1 ? gx[1] - gx[0] : 1.0;
    sg.hy = ny > 1 ? gy[1] - gy[0] : 1.0;
    const std::vector<int> in = region_mask(sg, Delta, D);
    double var = 0, norm = 0;
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        if (!in[j * nx + i]) continue;
        for (int c = 0; c < 3; ++c) {
          double m = 0, v = 0;
          auto val = [&](std::size_t s) {
            const std::size_t k = s * ny * nx + j * nx + i;
            return c == 0 ? sx[k] : c == 1 ? 0.5 * (sxy[k] + syx[k]) : sy[k];
          };
          for (std::size_t s = 0; s < ns; ++s) m += val(s) / ns;
          for (std::size_t s = 0; s < ns; ++s) v += (val(s) - m) * (val(s) - m) / (ns - 1);
          var += v;
          norm += m * m;
        }
      }
    double seed_wall = 0;
    for (const auto& k : seed_keys) {
      std::set<std::string> seen;
      seed_wall += cache.chain_wall_seconds("drag", k, seen) / seed_keys.size();
    }
    const double stress_wall = cache.wall_seconds("stress", stress_path->stem().string()) / ns;
    CsvTable t({"seeds", "expected_rel_l2_error", "wall_s", "seeds_in_artifact", "default"});
    PlotSeries s;
    std::vector<double> nv, ev;
    for (std::size_t n = 1; n <= 64; n *= 2) {
      const double err = std::sqrt(var / n / norm);
      const double wall = n * (seed_wall + stress_wall);
      t.row({std::to_string(n), CsvTable::num(err), CsvTable::num(wall), std::to_string(ns),
             n == ns ? "1" : "0"});
      std::printf(
          "  (d) %2zu seeds: expected error %.3g, %.0f s (%.1f s per seed chain + %.1f s of "
          "frames)%s\n",
          n, err, wall, seed_wall, stress_wall, n > ns ? " (extrapolated)" : "");
      if (n == ns) s.default_index = static_cast<int>(s.cost.size());
      s.cost.push_back(wall);
      s.error.push_back(err);
    }
    t.write(o.out / "coarsegrain_seeds.csv");
    s.label = "seeds 1 ... 64 (spread of " + std::to_string(ns) + "): order -0.5 in n";
    series.push_back(s);
  }
  bench::plot_error_against_cost(
      o.out / "coarsegrain.png",
      "Coarse-grained stress (F = 0.016, \\Delta = 20d): relative L2 error", "wall time (s)",
      "relative L2 error", series, render::Corner::bottom_right);
}

// ------------------------------------------------------------- 4. Airy fit

void study_airy(const Options& o, const CacheReader& cache) {
  std::printf("== 4 Airy fit\n");
  const auto stress_path = find_stress_artifact(cache);
  if (!stress_path) {
    std::printf("  no stress artifact in %s: skipped\n", cache.root().c_str());
    return;
  }
  const auto st = CacheReader::load(*stress_path);
  if (!st) return;
  using namespace analysis;
  const double Delta = st->scalar("Delta"), D = st->scalar("D");
  const Bipolar geo(Delta, D);
  const std::vector<double>& theta = st->f64("surface/theta");
  const std::vector<double>* comp[3] = {&st->f64("surface/upper/rr"), &st->f64("surface/upper/rt"),
                                        &st->f64("surface/upper/tt")};
  const int repeats = o.quick ? 20 : 200;

  // (a) Order of the surface series: relative RMS residual at the ring samples.
  CsvTable ta({"order", "ring_rel_rms_residual", "wall_s_per_fit", "default"});
  PlotSeries sa;
  std::vector<double> nv, rv;
  for (int n = 4; n <= 12; ++n) {
    WallTimer timer;
    double num = 0, den = 0;
    for (int r = 0; r < repeats; ++r) {
      num = den = 0;
      for (const auto* v : comp) {
        const FourierSeries f = fourier_least_squares(theta, *v, n);
        for (std::size_t k = 0; k < theta.size(); ++k) {
          num += (f(theta[k]) - (*v)[k]) * (f(theta[k]) - (*v)[k]);
          den += (*v)[k] * (*v)[k];
        }
      }
    }
    const double wall = timer.seconds() / repeats;
    const double res = std::sqrt(num / den);
    ta.row(
        {std::to_string(n), CsvTable::num(res), CsvTable::num(wall), n == kAiryOrder ? "1" : "0"});
    std::printf("  (a) order %2d: ring residual %.4f, %.2e s per fit of the three components\n", n,
                res, wall);
    if (n == kAiryOrder) sa.default_index = static_cast<int>(sa.cost.size());
    sa.cost.push_back(wall);
    sa.error.push_back(res);
    nv.push_back(n);
    rv.push_back(res);
  }
  ta.write(o.out / "airy_series.csv");
  const double pa = observed_order(nv, rv);
  sa.label =
      "ring residual of the order-n series (n = 4 ... 12): order " + order_text(pa) + " in n";

  // (b) Airy reconstruction from the order-8 series truncated to n.
  WallTimer tc;
  const AiryFitMatrix C = airy_fit_matrix(geo);
  const double wall_C = tc.seconds();
  const auto& gx = st->f64("grid/x");
  const auto& gy = st->f64("grid/y");
  Grid2D grid;
  grid.nx = static_cast<int>(gx.size());
  grid.ny = static_cast<int>(gy.size());
  grid.x0 = gx.front();
  grid.y0 = gy.front();
  grid.hx = gx[1] - gx[0];
  grid.hy = gy[1] - gy[0];
  const auto& dxx = st->f64("field/sigma_xx");
  const auto& dxy = st->f64("field/sigma_xy");
  const auto& dyx = st->f64("field/sigma_yx");
  const auto& dyy = st->f64("field/sigma_yy");
  std::vector<double> sym_xy(dxy.size());
  for (std::size_t k = 0; k < dxy.size(); ++k) sym_xy[k] = 0.5 * (dxy[k] + dyx[k]);
  std::array<FourierSeries, 3> full;
  for (int c = 0; c < 3; ++c) full[c] = fourier_least_squares(theta, *comp[c], kAiryOrder);
  auto reconstruct = [&](int n, double& wall) {
    WallTimer timer;
    std::array<FourierSeries, 3> cut = full;
    for (auto& f : cut)
      for (int m = n + 1; m <= kAiryOrder; ++m) f.c[m] = f.s[m] = 0.0;
    const AiryFitResult fit = airy_fit_solve(C, airy_surface_vector(cut[0], cut[1], cut[2]));
    CartesianStressField field = airy_reconstruct(fit.X, geo, grid);
    wall = timer.seconds();
    return field;
  };
  double wall8 = 0;
  const CartesianStressField f8 = reconstruct(kAiryOrder, wall8);
  std::vector<int> mask = region_mask(grid, Delta, D);
  for (std::size_t k = 0; k < mask.size(); ++k) mask[k] = mask[k] && std::isfinite(f8.xx[k]);
  CsvTable tb(
      {"input_order", "rel_l2_vs_dem", "rel_l2_vs_order8", "wall_s", "wall_s_matrix_C", "default"});
  PlotSeries sb;
  std::vector<double> n2, e2;
  for (int n = 4; n <= 12; ++n) {
    double wall = 0;
    const CartesianStressField f = reconstruct(std::min(n, kAiryOrder), wall);
    for (int r = 1; r < 5; ++r) {  // wall time: best of five identical solves
      double again = 0;
      reconstruct(std::min(n, kAiryOrder), again);
      wall = std::min(wall, again);
    }
    const double e_dem = relative_l2({&f.xx, &f.xy, &f.yy}, {&dxx, &sym_xy, &dyy}, mask);
    const double e_8 = relative_l2({&f.xx, &f.xy, &f.yy}, {&f8.xx, &f8.xy, &f8.yy}, mask);
    tb.row({std::to_string(n), CsvTable::num(e_dem), CsvTable::num(e_8), CsvTable::num(wall),
            CsvTable::num(wall_C), n == kAiryOrder ? "1" : "0"});
    std::printf(
        "  (b) input order %2d%s: L2 error vs DEM %.4f, vs order 8 %.3g, %.3f s (+ %.3f s for C)\n",
        n, n > kAiryOrder ? " (= 8: the fit uses n <= 8 only)" : "", e_dem, e_8, wall, wall_C);
    if (n == kAiryOrder) sb.default_index = static_cast<int>(sb.cost.size());
    if (n <= kAiryOrder) {
      sb.cost.push_back(wall + wall_C);
      sb.error.push_back(e_dem);
      if (n < kAiryOrder) {
        n2.push_back(n);
        e2.push_back(e_8);
      }
    }
  }
  tb.write(o.out / "airy_truncation.csv");
  sb.label = "Airy field L2 error vs DEM, input truncated to n = 4 ... 8";
  PlotSeries sc;  // the same runs: the truncation error itself
  for (std::size_t i = 0; i < n2.size(); ++i) {
    sc.cost.push_back(sb.cost[i]);
    sc.error.push_back(e2[i]);
  }
  const double pc = observed_order(n2, e2);
  sc.label =
      "Airy field truncated to n = 4 ... 7 vs the n = 8 field: order " + order_text(pc) + " in n";
  std::printf("  (b) truncation error vs n: order %s\n", order_text(pc).c_str());
  bench::plot_error_against_cost(
      o.out / "airy.png", "Airy fit: surface Fourier order n (default 8; the fit uses n <= 8)",
      "wall time (s)", "relative error", {sa, sb, sc});
}

// ----------------------------------------------------------- 5. yield search

// The steady keys of a yield search's probes, in probe order (the artifact's
// comma-separated `probe_keys` attribute).
std::vector<std::string> probe_keys(const io::ArtifactData& yield) {
  std::vector<std::string> keys;
  std::string cur;
  for (char c : yield.attribute("probe_keys") + ",") {
    if (c == ',') {
      if (!cur.empty()) keys.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return keys;
}

void study_yield(const Options& o, const CacheReader& cache) {
  std::printf("== 5 yield search\n");
  CsvTable t({"search", "mu_b", "probe", "force", "moved", "F_lo", "F_hi", "relative_width",
              "probe_wall_s", "cumulative_wall_s", "relative_width_target", "final"});
  std::vector<PlotSeries> series;
  std::set<std::string> plotted;  // (mu_b, probe forces) of the searches drawn
  int searches = 0;
  for (const auto& path : cache.artifacts("yield")) {
    const auto y = CacheReader::load(path);
    if (!y || !y->has_attribute("probe_keys")) continue;
    const auto m = CacheReader::json_attribute(path, "granudrag_manifest");
    const auto& params = m["params"];
    const double mu_b = params.value("bottom.mu_b", std::nan(""));
    const double target = params.value("yield.relative_width", std::nan(""));
    const double max_time = params.value("drag.max_time", std::nan(""));
    const std::string label = "\\mu_b = " + fmt(mu_b, 2) + ", max\\_time " + fmt(max_time, 5);
    const std::vector<std::string> keys = probe_keys(*y);
    const auto& force = y->f64("probe_force");
    const auto& moves = y->i64("probe_moves");
    if (keys.size() != force.size()) continue;
    std::set<std::string> seen;
    double cum = 0, f_lo = -INFINITY, f_hi = INFINITY;
    PlotSeries s;
    std::vector<double> widths;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const double w = cache.chain_wall_seconds("steady", keys[k], seen);
      cum += w;
      if (moves[k])
        f_hi = std::min(f_hi, force[k]);
      else
        f_lo = std::max(f_lo, force[k]);
      const double rel = std::isfinite(f_lo) && std::isfinite(f_hi)
                             ? (f_hi - f_lo) / (0.5 * (f_hi + f_lo))
                             : std::nan("");
      t.row({path.stem().string().substr(0, 12), CsvTable::num(mu_b), std::to_string(k + 1),
             CsvTable::num(force[k]), moves[k] ? "1" : "0",
             CsvTable::num(std::isfinite(f_lo) ? f_lo : std::nan("")),
             CsvTable::num(std::isfinite(f_hi) ? f_hi : std::nan("")), CsvTable::num(rel),
             CsvTable::num(w), CsvTable::num(cum), CsvTable::num(target),
             k + 1 == keys.size() ? "1" : "0"});
      s.cost.push_back(cum);
      s.error.push_back(rel);
      if (std::isfinite(rel)) widths.push_back(rel);
    }
    s.default_index = static_cast<int>(s.cost.size()) - 1;
    // Halving rate: geometric mean of width ratios between bracketed probes.
    const double per_probe =
        widths.size() >= 2 ? std::pow(widths.back() / widths.front(), 1.0 / (widths.size() - 1))
                           : std::nan("");
    std::printf("  %s (%s): %zu probes, final width %s (target %s), %.0f s; width x %s per probe\n",
                path.stem().string().substr(0, 12).c_str(), label.c_str(), keys.size(),
                fmt(widths.empty() ? std::nan("") : widths.back()).c_str(), fmt(target).c_str(),
                cum, fmt(per_probe).c_str());
    s.label = label + ": width x" + fmt(per_probe, 2) + " per probe";
    ++searches;
    // The figure shows the paper profile's searches (target width 0.05,
    // drag.max_time 8000 t0), each distinct search once.
    std::string id = fmt(mu_b, 6);
    for (double f : force) id += "," + fmt(f, 17);
    if (target == 0.05 && max_time == 8000.0 && plotted.insert(id).second) series.push_back(s);
  }
  if (searches == 0) {
    std::printf("  no yield artifact in %s: skipped\n", cache.root().c_str());
    return;
  }
  t.write(o.out / "yield.csv");
  bench::plot_error_against_cost(
      o.out / "yield.png", "Yield search: relative bracket width after each probe (marked: final)",
      "cumulative probe wall time (s)", "(F_{hi} - F_{lo}) / F_Y", series);
}

// ------------------------------------------------ 1d. F_Y against the time step

// The yield searches of configs/convergence-yield.yaml (cache passed with
// --yield-cache): one per time step. The time step of a search is the `dt` of
// the drag run behind its first probe. Error: |F_Y(dt) - F_Y(ref)| / F_Y(ref)
// with ref the smallest dt, plotted against the wall time of the search and
// everything upstream of it; each search's own bracket (F_hi - F_lo) / F_Y is
// the resolution, written beside it.
void study_yield_timestep(const Options& o) {
  std::printf("== 1d F_Y against the time step\n");
  if (o.yield_cache.empty()) {
    std::printf("  run configs/convergence-yield.yaml and pass its cache with --yield-cache\n");
    return;
  }
  const CacheReader cache(o.yield_cache);
  struct Row {
    double dt, f_lo, f_hi, f_y, wall;
  };
  std::vector<Row> rows;
  for (const auto& path : cache.artifacts("yield")) {
    const auto y = CacheReader::load(path);
    if (!y || !y->has_attribute("probe_keys")) continue;
    const auto m = CacheReader::json_attribute(path, "granudrag_manifest");
    if (m["params"].value("yield.relative_width", 0.0) != 0.02) continue;
    const std::vector<std::string> keys = probe_keys(*y);
    if (keys.empty()) continue;
    const std::string& first = keys.front();
    // steady -> drag: the drag run of the first probe holds dt.
    const auto sm =
        CacheReader::json_attribute(cache.artifact("steady", first), "granudrag_manifest");
    if (!sm.is_object() || !sm.contains("upstream") || !sm["upstream"].contains("drag")) continue;
    const auto drag =
        CacheReader::load(cache.artifact("drag", sm["upstream"]["drag"].get<std::string>()));
    if (!drag) continue;
    std::set<std::string> seen;
    double wall = cache.chain_wall_seconds("yield", path.stem().string(), seen);
    for (const std::string& k : keys) wall += cache.chain_wall_seconds("steady", k, seen);
    rows.push_back(
        {drag->scalar("dt"), y->scalar("F_lo"), y->scalar("F_hi"), y->scalar("F_Y"), wall});
  }
  if (rows.size() < 2) {
    std::printf("  fewer than two searches with yield.relative_width 0.02 in %s: skipped\n",
                cache.root().c_str());
    return;
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return a.dt != b.dt ? a.dt > b.dt : a.wall < b.wall;
  });
  // With rotating disks the automatic step is capped at t_c/37.7 (the
  // tangential dashpot bound, docs/stability.md), so the coarser requests run
  // at that step: the same search, kept once (the cheaper run).
  rows.erase(std::unique(rows.begin(), rows.end(),
                         [](const Row& a, const Row& b) { return a.dt == b.dt; }),
             rows.end());
  const Row& ref = rows.back();
  const double tc = 3.14159265358979323846;  // t_c of the small-small pair, t0
  // Each F_Y is known to its bracket only, so the error plotted is the bound
  // |F_Y(dt) - F_Y(ref)| <= |midpoint difference| + both half-brackets.
  CsvTable t({"tc_over_dt", "dt_t0", "F_lo", "F_hi", "F_Y", "relative_bracket",
              "midpoint_difference_vs_finest", "error_bound_vs_finest", "wall_s"});
  PlotSeries s;
  s.label = "F_Y (\\mu_b = 0.2, \\Delta = 15d): bound on the error against the finest dt";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const double diff = std::fabs(r.f_y - ref.f_y) / ref.f_y;
    const double bound =
        (std::fabs(r.f_y - ref.f_y) + 0.5 * (r.f_hi - r.f_lo) + 0.5 * (ref.f_hi - ref.f_lo)) /
        ref.f_y;
    const double bracket = (r.f_hi - r.f_lo) / r.f_y;
    t.row({CsvTable::num(tc / r.dt), CsvTable::num(r.dt), CsvTable::num(r.f_lo),
           CsvTable::num(r.f_hi), CsvTable::num(r.f_y), CsvTable::num(bracket), CsvTable::num(diff),
           CsvTable::num(bound), CsvTable::num(r.wall)});
    std::printf(
        "  dt = t_c/%.1f: F_Y in (%.5f, %.5f], midpoint %.5f, bracket %.1f%%, midpoint difference "
        "to t_c/%.0f %.2f%%, error bound %.2f%%, %.0f s\n",
        tc / r.dt, r.f_lo, r.f_hi, r.f_y, 100 * bracket, tc / ref.dt, 100 * diff, 100 * bound,
        r.wall);
    if (i + 1 < rows.size()) {
      s.cost.push_back(r.wall);
      s.error.push_back(bound);
      if (std::fabs(tc / r.dt - 50.0) < 0.5) s.default_index = static_cast<int>(s.cost.size()) - 1;
    }
  }
  t.write(o.out / "yield_timestep.csv");
  bench::plot_error_against_cost(o.out / "yield_timestep.png",
                                 "F_Y against the time step (t_c/37.7 ... t_c/400; marked: t_c/50)",
                                 "wall time of the search (s)",
                                 "bound on |F_Y - F_Y(finest dt)| / F_Y", {s});
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "quick")
      o.quick = true;
    else if (a == "--out" && i + 1 < argc)
      o.out = argv[++i];
    else if (a == "--cache" && i + 1 < argc)
      o.cache = argv[++i];
    else if (a == "--only" && i + 1 < argc)
      o.only = argv[++i];
    else if (a == "--scene-cache" && i + 1 < argc)
      o.scene_cache = argv[++i];
    else if (a == "--yield-cache" && i + 1 < argc)
      o.yield_cache = argv[++i];
    else {
      std::fprintf(
          stderr,
          "usage: bench_accuracy [quick] [--out DIR] [--cache DIR] [--scene-cache DIR] "
          "[--yield-cache DIR] [--only timestep|yield_dt|runlength|coarsegrain|airy|yield]\n");
      return 2;
    }
  }
  fs::create_directories(o.out);
  const CacheReader cache(o.cache);
  std::printf("bench_accuracy (%s): output %s, cache %s (read only)\n", o.quick ? "quick" : "full",
              o.out.c_str(), o.cache.c_str());
  WallTimer total;
  auto want = [&](const char* name) { return o.only.empty() || o.only == name; };
  try {
    if (want("timestep")) {
      study_timestep(o);
      study_timestep_scene(o);
      study_yield_timestep(o);
    }
    if (o.only == "yield_dt") study_yield_timestep(o);
    if (want("runlength")) study_runlength(o, cache);
    if (want("coarsegrain")) study_coarsegrain(o, cache);
    if (want("airy")) study_airy(o, cache);
    if (want("yield")) study_yield(o, cache);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_accuracy: %s\n", e.what());
    return 1;
  }
  std::printf("total wall time %.1f s\n", total.seconds());
  return 0;
}
