// Study 3 of bench_accuracy (accuracy_studies.h): the coarse-grained stress.
#include "accuracy_studies.h"

namespace granudrag::bench::accuracy {

namespace {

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

void study_coarsegrain_impl(const Options& o, const CacheReader& cache) {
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
    const auto& gx = stress->f64("field/x");
    const auto& gy = stress->f64("field/y");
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

}  // namespace

void study_coarsegrain(const Options& o, const CacheReader& cache) {
  study_coarsegrain_impl(o, cache);
}

}  // namespace granudrag::bench::accuracy
