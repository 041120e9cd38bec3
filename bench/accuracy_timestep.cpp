// Study 1 of bench_accuracy (accuracy_studies.h): the time step.
#include "accuracy_studies.h"

namespace granudrag::bench::accuracy {

namespace {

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

void study_timestep_impl(const Options& o) {
  std::printf("== 1 time step\n");
  const dem::Scene scene = small_bed_scene();
  const dem::DynamicsParams defaults;
  const dem::ContactParams& contact = defaults.contact;
  const double tc = dem::shortest_collision_time(scene, defaults);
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
  const double exact = dem::normal_restitution(contact, 0.5);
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

void study_timestep_scene_impl(const Options& o) {
  if (o.scene_cache.empty()) {
    std::printf(
        "  (c) paper scene: run configs/convergence.yaml and pass its cache with --scene-cache\n");
    return;
  }
  const CacheReader cache(o.scene_cache);
  timestep_scene_runs(cache, o, 1000.0, 500.0, "timestep_scene", false);
  timestep_scene_runs(cache, o, 16000.0, 8000.0, "timestep_scene_long", true);
}

}  // namespace

void study_timestep(const Options& o) {
  study_timestep_impl(o);
}

void study_timestep_scene(const Options& o) {
  study_timestep_scene_impl(o);
}

}  // namespace granudrag::bench::accuracy
