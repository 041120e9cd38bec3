// How the cost grows with N (docs/performance.md): the paper's set-up at
// N = 1k, 4k, 16k, 64k and 256k disks, phi = 0.80, aspect ratio 1.5, two
// intruders D = 10 d, Delta = 20 d; the box from the size model (App. A,
// model::solve_system_size, as the size stage does), packed by FIRE, warmed
// up at F_drag = 2.5e-2 k_n d with rotating disks and bottom friction, then
// timed. Reports particle-steps per second (flat in N if the neighbour grid
// and the force loop are O(N) and the hot arrays stay cache-friendly), the
// pack time, and the memory per particle: the growth of the heap in use
// (mallinfo2) while the 1-thread simulation of that N is built and warmed
// up, divided by N; and the candidate-list builds and contact-list
// draws per 1000 steps.
//
// After the table, the machine's own rate at each N: one core streaming
// through as many bytes as the engine holds for that N (600 per particle),
// nine arrays of doubles, eight read and one written per element, best
// pass, in GB/s (after every simulation, so that its arrays do not enter the
// memory column). A loop that does nothing but stream shows how much slower
// the memory gets as the data outgrow each cache; the engine, which also
// computes, slows by less where its arithmetic bounds it.
//
// Each size is timed on at least 4e7 particle-steps (steps = max(steps,
// 4e7 / N), so that the small systems do not run for a few hundredths of a
// second), three times in a row, and the best of the three is reported.
//
// With threads = 2 each size also runs the same packing on two threads, the
// timed runs interleaved (1, 2, 1, 2, 1, 2: the VM's changes of speed fall on
// both alike, and both compute the same bits), and prints the 2-thread rate,
// the speed-up (best over best) and the two-core capacity at that size: two
// 1-thread copies run at once, their summed rate over one alone
// (core_latency.h), the ceiling a 2-thread run could reach on this machine
// then, with its memory shared by two cores.
//
// `order` renumbers the packing's mobile disks before the run (disk_order.h):
// rows (the packer's order, the default), hilbert or random, to measure what
// the order of the per-disk arrays costs.
//
//   bench_scaling [max_N] [steps] [threads] [min_N] [order]
//     defaults 256000, at least 1000 timed steps (after 500 warm-up steps), 1 thread,
//     from N = 1000 (min_N = max_N runs one size, to interleave two builds at it), rows
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core_latency.h"
#include "dem/dem.h"
#include "disk_order.h"
#include "size_scene.h"

using namespace granudrag;

namespace {

// Heap bytes in use (glibc's mallinfo2: the arenas' allocated bytes and the
// mmap'd blocks), MiB.
double heap_in_use_mib() {
  const struct mallinfo2 m = ::mallinfo2();
  return double(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The bytes per particle the streaming reference runs through: about what
// the engine holds (the memory column, 575-601 from 4k on).
constexpr double kStreamBytesPerParticle = 600.0;

// out[i] = the sum of the eight inputs at i.
void stream_pass(std::size_t n, double* __restrict out, const double* __restrict a,
                 const double* __restrict b, const double* __restrict c, const double* __restrict d,
                 const double* __restrict e, const double* __restrict f, const double* __restrict g,
                 const double* __restrict h) {
  for (std::size_t i = 0; i < n; ++i)
    out[i] = a[i] + b[i] + c[i] + d[i] + e[i] + f[i] + g[i] + h[i];
}

// GB/s (bytes read and written per second) of stream_pass over `bytes` of
// data in all, best of at least five passes and about 2e9 bytes.
double stream_rate(double bytes) {
  constexpr int kArrays = 9;
  const auto n =
      std::max<std::size_t>(1024, static_cast<std::size_t>(bytes / (kArrays * sizeof(double))));
  std::vector<std::vector<double>> v(kArrays, std::vector<double>(n));
  for (int k = 0; k < kArrays; ++k)
    for (std::size_t i = 0; i < n; ++i) v[k][i] = 1e-3 * double(i) + k;
  const int passes = std::max(5, static_cast<int>(2e9 / (double(n) * kArrays * sizeof(double))));
  double best = std::numeric_limits<double>::infinity();
  for (int p = 0; p < passes; ++p) {
    const auto t0 = std::chrono::steady_clock::now();
    stream_pass(n, v[0].data(), v[1].data(), v[2].data(), v[3].data(), v[4].data(), v[5].data(),
                v[6].data(), v[7].data(), v[8].data());
    best = std::min(best, seconds_since(t0));
  }
  if (v[0][n / 2] < 0) std::printf("?");  // keeps the passes
  return double(n) * kArrays * sizeof(double) / best / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  const std::int64_t max_n = argc > 1 ? std::atoll(argv[1]) : 256000;
  const long steps = argc > 2 ? std::atol(argv[2]) : 1000;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  const std::int64_t min_n = argc > 4 ? std::atoll(argv[4]) : 0;
  const std::string order = argc > 5 ? argv[5] : "rows";
  if (threads != 1 && threads != 2) {
    std::fprintf(stderr, "bench_scaling: threads must be 1 or 2\n");
    return 2;
  }
  std::printf("disk order: %s\n", order.c_str());
  std::printf("%8s %8s %9s %7s %10s %8s %12s %14s", "N", "Lx [d]", "Ly [d]", "phi", "pack [s]",
              "steps", "best run [s]", "p-steps/s");
  if (threads == 2) std::printf(" %14s %9s %9s", "2 thr p-s/s", "speed-up", "capacity");
  std::printf(" %12s %10s %10s\n", "B/particle", "builds/1k", "draws/1k");
  std::vector<std::int64_t> sizes;
  bool bits_differ = false;  // 1 and 2 threads must give the same state: a failure
  for (std::int64_t n : {1000, 4000, 16000, 64000, 256000}) {
    if (n > max_n) break;
    if (n < min_n) continue;
    const dem::Scene scene = bench::size_model_scene(n);

    const dem::PackParams pp = bench::size_model_packing();
    const auto tp = std::chrono::steady_clock::now();
    const dem::PackResult packed = dem::pack(scene, pp, 2024);
    const double pack_s = seconds_since(tp);
    const dem::State start = bench::reorder_mobile_disks(packed.state, order);

    dem::DynamicsParams p;
    p.drag_force = 2.5e-2;
    p.rotation = true;
    p.threads = 1;
    const double heap0 = heap_in_use_mib();
    dem::Simulation sim(scene, p, start);
    sim.run(500);
    const double particles = double(start.size());
    const double bytes = (heap_in_use_mib() - heap0) * 1024.0 * 1024.0 / particles;
    std::unique_ptr<dem::Simulation> sim2;
    if (threads == 2) {
      dem::DynamicsParams p2 = p;
      p2.threads = 2;
      sim2 = std::make_unique<dem::Simulation>(scene, p2, start);
      sim2->run(500);
    }
    const long timed = std::max<long>(steps, static_cast<long>(4e7 / double(n)));
    double run_s = std::numeric_limits<double>::infinity(), run2_s = run_s;
    const std::int64_t builds0 = sim.neighbor_rebuilds(), draws0 = sim.contact_list_draws();
    for (int repeat = 0; repeat < 3; ++repeat) {
      auto t0 = std::chrono::steady_clock::now();
      sim.run(timed);
      run_s = std::min(run_s, seconds_since(t0));
      if (sim2) {
        t0 = std::chrono::steady_clock::now();
        sim2->run(timed);
        run2_s = std::min(run2_s, seconds_since(t0));
      }
    }
    // List upkeep over the three timed runs, per 1000 steps.
    const double per_k = 1000.0 / (3.0 * double(timed));
    sizes.push_back(static_cast<std::int64_t>(start.size()));
    const double rate = particles * double(timed) / run_s;
    std::printf("%8lld %8.0f %9.2f %7.4f %10.2f %8ld %12.3f %14.4g", static_cast<long long>(n),
                scene.lx, scene.ly, packed.phi, pack_s, timed, run_s, rate);
    if (sim2) {
      if (sim2->step_count() != sim.step_count() ||
          dem::hash_state(sim2->state()) != dem::hash_state(sim.state())) {
        std::printf(" (1 and 2 threads differ!)");
        bits_differ = true;
      }
      const double capacity = bench::two_core_capacity([&] {
        dem::Simulation copy(scene, p, start);
        const long k = std::max<long>(timed / 2, 200);
        const auto t0 = std::chrono::steady_clock::now();
        copy.run(k);
        return particles * double(k) / seconds_since(t0);
      });
      std::printf(" %14.4g %8.2fx %8.2fx", particles * double(timed) / run2_s, run_s / run2_s,
                  capacity);
    }
    std::printf(" %12.0f %10.1f %10.1f\n", bytes, per_k * double(sim.neighbor_rebuilds() - builds0),
                per_k * double(sim.contact_list_draws() - draws0));
    std::fflush(stdout);
  }
  std::printf("one core streaming through %.0f bytes per particle (8 arrays read, 1 written):\n",
              kStreamBytesPerParticle);
  for (const std::int64_t n : sizes) {
    const double bytes = kStreamBytesPerParticle * double(n);
    std::printf("%8lld particles, %6.1f MB: %6.1f GB/s\n", static_cast<long long>(n), 1e-6 * bytes,
                stream_rate(bytes));
  }
  return bits_differ ? 1 : 0;
}
