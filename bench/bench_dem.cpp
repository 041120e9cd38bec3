// DEM throughput on the paper scene: N = 4000 disks incl. 124 wall disks,
// two intruders (D = 10 d, Delta = 20 d), bottom friction, F_drag = 2.5e-2
// k_n d, default dt = t_c/50. Reports particle-steps per second (4002
// particles per step) on 1 and 2 threads and the peak resident memory
// (getrusage). Plain main so it runs with no extra dependency.
//
//   bench_dem [steps] [repeats] [skin] [drag] [max_threads] [rotation]
//     defaults 20000 steps, best of 3 repeats, the default Verlet skin and
//     F_drag = 2.5e-2 k_n d, threads 1 and 2, no disk rotation (rotation = 1
//     integrates it, as the paper configuration does).
//   bench_dem --skin-scan [steps] [rounds] [drag] [rotation] skin...
//     one thread, the same warmed-up state timed with each neighbour skin in
//     turn, run by run (skin a, b, c, a, b, c, ...) so that the machine's
//     changes of speed fall on all of them alike; best and median per skin.
//     The skin changes no bit of a trajectory, only the work per step.
//   bench_dem --list-build [builds] [skin]
//     the time of one neighbour-list build (binning, then the half list with
//     its transpose) of the packed paper scene on one thread, best of 5 runs
//     of `builds` builds each.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core_latency.h"
#include "dem/dem.h"
#include "dem/neighbor.h"

using namespace granudrag::dem;

namespace {

// The paper scene packed at phi = 0.80 with the benchmarks' seed.
State packed_paper_state(const Scene& scene) {
  PackParams pp;
  pp.target_phi = 0.80;
  return pack(scene, pp, 2024).state;
}

int skin_scan(int argc, char** argv) {
  const long steps = argc > 2 ? std::atol(argv[2]) : 3000;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 7;
  DynamicsParams p;
  p.drag_force = argc > 4 ? std::atof(argv[4]) : 2.5e-2;
  p.rotation = argc > 5 && std::atoi(argv[5]) != 0;
  std::vector<double> skins;
  for (int a = 6; a < argc; ++a) skins.push_back(std::atof(argv[a]));
  if (skins.empty()) skins = {0.3, 0.2, 0.15, 0.1};
  const Scene scene = paper_scene();
  Simulation warm(scene, p, packed_paper_state(scene));
  warm.run(20000);
  const State start = warm.state();
  std::printf("skin scan: F_drag = %.3g, rotation %s, %ld steps per run, %d rounds, 1 thread\n",
              p.drag_force, p.rotation ? "on" : "off", steps, rounds);
  std::vector<std::vector<double>> rates(skins.size());
  std::vector<std::int64_t> rebuilds(skins.size()), listed(skins.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 0; k < skins.size(); ++k) {
      DynamicsParams q = p;
      q.neighbor_skin = skins[k];
      Simulation sim(scene, q, start);
      const auto t0 = std::chrono::steady_clock::now();
      sim.run(steps);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rates[k].push_back(static_cast<double>(start.size()) * static_cast<double>(steps) / sec);
      rebuilds[k] = sim.neighbor_rebuilds();
      listed[k] = sim.neighbor_pairs();
    }
  for (std::size_t k = 0; k < skins.size(); ++k) {
    std::vector<double> v = rates[k];
    std::sort(v.begin(), v.end());
    std::printf(
        "skin %.3g d: best %.3e, median %.3e particle-steps/s (%lld rebuilds, %lld listed "
        "pairs)\n",
        skins[k], v.back(), v[v.size() / 2], static_cast<long long>(rebuilds[k]),
        static_cast<long long>(listed[k]));
  }
  return 0;
}

int list_build(int argc, char** argv) {
  const int builds = argc > 2 ? std::atoi(argv[2]) : 1000;
  const double skin = argc > 3 ? std::atof(argv[3]) : DynamicsParams{}.neighbor_skin;
  const Scene scene = paper_scene();
  const State st = packed_paper_state(scene);
  std::vector<double> x, y, r;
  std::vector<std::uint8_t> fixed;
  double r_max = 0.0;
  for (std::size_t i = 0; i < st.size(); ++i) {
    if (st.kind[i] == static_cast<std::int32_t>(Kind::Intruder)) continue;
    x.push_back(st.x[i]);
    y.push_back(st.y[i]);
    r.push_back(st.radius[i]);
    fixed.push_back(st.kind[i] == static_cast<std::int32_t>(Kind::Wall) ? 1 : 0);
    r_max = std::max(r_max, st.radius[i]);
  }
  const auto n = static_cast<std::int32_t>(x.size());
  CellGrid grid;
  grid.setup(scene.lx, -0.5 * scene.ly - r_max, 0.5 * scene.ly + r_max, 2.0 * r_max + skin);
  const DiskArrays d{x.data(), y.data(), r.data(), fixed.data(), n, scene.lx};
  HalfList list;
  ListScratch scratch;
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int b = 0; b < builds; ++b) {
      grid.bin(x.data(), y.data(), n);
      build_half_list(grid, d, skin, list, scratch);
    }
    best = std::min(
        best,
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
            builds);
  }
  std::printf("list build: %d disks, %zu pairs at skin %.3g d, %d x %d cells: %.1f us per build\n",
              n, list.pairs(), skin, grid.nx(), grid.ny(), best);
  // The contact list drawn from it, springs carried.
  DynamicsParams at_skin;
  at_skin.neighbor_skin = skin;
  const double contact_skin = resolve_contact_skin(at_skin);
  const std::vector<double> list_xi(list.pairs(), 0.0);
  HalfList contacts;
  std::vector<double> contact_xi;
  std::vector<std::int32_t> from_list;
  double best_draw = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int b = 0; b < builds; ++b)
      filter_half_list(list, list_xi, d, contact_skin, contacts, contact_xi, from_list, scratch);
    best_draw = std::min(
        best_draw,
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
            builds);
  }
  std::printf("contact list drawn from it: %zu pairs at skin %.3g d: %.1f us per draw\n",
              contacts.pairs(), contact_skin, best_draw);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--list-build") return list_build(argc, argv);
  if (argc > 1 && std::string(argv[1]) == "--skin-scan") return skin_scan(argc, argv);
  const long steps = argc > 1 ? std::atol(argv[1]) : 20000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const Scene scene = paper_scene();
  // Warm the bed up: equilibrate, then drag for a while so contacts and
  // neighbour rebuilds look like a production run.
  DynamicsParams p;
  p.drag_force = argc > 4 ? std::atof(argv[4]) : 2.5e-2;
  if (argc > 3) p.neighbor_skin = std::atof(argv[3]);
  p.rotation = argc > 6 && std::atoi(argv[6]) != 0;
  std::printf("disk rotation: %s\n", p.rotation ? "on" : "off");
  State start;
  {
    Simulation warm(scene, p, packed_paper_state(scene));
    warm.run(20000);
    start = warm.state();
    std::printf(
        "after 20000 warm-up steps: intruder x = %.4f d, V = %.3e d/t0, F_drag = %.3g, skin = %.3g "
        "d\n",
        warm.intruder_x(0), warm.intruder_vx(0), p.drag_force, p.neighbor_skin);
  }
  const double particles = static_cast<double>(start.size());
  std::printf("paper scene: %zu particles (%lld mobile, %lld wall, 2 intruders), dt = %.5f t0\n",
              start.size(), static_cast<long long>(start.count(Kind::Mobile)),
              static_cast<long long>(start.count(Kind::Wall)), default_time_step(scene, p.contact));
  double rate1 = 0.0;
  const int max_threads = argc > 5 ? std::atoi(argv[5]) : 2;
  for (int threads = 1; threads <= max_threads; ++threads) {
    p.threads = threads;
    double best = 0.0;
    std::int64_t rebuilds = 0;
    std::size_t contacts = 0;
    std::int64_t listed = 0;
    for (int r = 0; r < repeats; ++r) {
      Simulation sim(scene, p, start);
      const auto t0 = std::chrono::steady_clock::now();
      sim.run(steps);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best = std::max(best, particles * static_cast<double>(steps) / sec);
      rebuilds = sim.neighbor_rebuilds();
      contacts = sim.contacts().size();
      listed = sim.neighbor_pairs();
    }
    if (threads == 1) rate1 = best;
    std::printf(
        "threads %d: %.3e particle-steps/s (best of %d x %ld steps; %lld list rebuilds, %zu "
        "contacts of %lld listed pairs)%s\n",
        threads, best, repeats, steps, static_cast<long long>(rebuilds), contacts,
        static_cast<long long>(listed), threads == 1 ? "" : "");
    if (threads == 2) {
      std::printf("speed-up on 2 threads: %.2fx (core-to-core round trip now: %.0f ns)\n",
                  best / rate1, granudrag::bench::core_round_trip_ns());
      DynamicsParams p1 = p;
      p1.threads = 1;
      const double capacity = granudrag::bench::two_core_capacity([&] {
        Simulation sim(scene, p1, start);
        const auto t0 = std::chrono::steady_clock::now();
        sim.run(steps);
        return particles * static_cast<double>(steps) /
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      });
      std::printf(
          "two-core capacity now: %.2fx (two independent 1-thread runs at once against one "
          "alone: the ceiling of any 2-thread speed-up)\n",
          capacity);
    }
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak resident memory: %.1f MiB\n", static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}
