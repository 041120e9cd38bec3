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

#include "accuracy_studies.h"

using namespace granudrag::bench::accuracy;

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
