// Core-to-core round trip: two threads pass one cache line back and forth;
// and the two-core capacity: how much faster two independent copies of one
// run go, together, than one alone.
//
// A two-thread DEM step moves the disks along its thread shares' common edge
// and the barrier flags from one core to the other, so its speed-up over one
// thread depends on how long one such transfer takes. On a virtual machine
// that changes from minute to minute (the host moves the virtual CPUs
// between core complexes), so the benchmarks print it beside every
// two-thread number. The capacity is the ceiling of any two-thread speed-up
// at that moment: where the host gives the two virtual CPUs less than two
// cores' worth of time, two copies that share nothing at all are slower
// each than one alone.
#pragma once

#include <sched.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>
#include <thread>

namespace granudrag::bench {

// Mean round trip in nanoseconds over `trips` exchanges; NaN when the
// calling thread may run on one CPU only (e.g. pinned by OMP_PROC_BIND): the
// second thread inherits that mask, and two spinning threads on one CPU
// would hand the line over once per time slice.
inline double core_round_trip_ns(long trips = 100000) {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  if (sched_getaffinity(0, sizeof mask, &mask) != 0 || CPU_COUNT(&mask) < 2)
    return std::numeric_limits<double>::quiet_NaN();
  alignas(64) std::atomic<long> flag{0};
  std::thread other([&] {
    for (long i = 0; i < trips; ++i) {
      while (flag.load(std::memory_order_acquire) != 2 * i + 1) {
      }
      flag.store(2 * i + 2, std::memory_order_release);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < trips; ++i) {
    flag.store(2 * i + 1, std::memory_order_release);
    while (flag.load(std::memory_order_acquire) != 2 * i + 2) {
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  other.join();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / static_cast<double>(trips);
}

// Rate of run_once() (a rate, e.g. particle-steps per second) run in two
// threads at once, summed, over its rate alone (the better of a solo run
// before and one after). run_once must be safe to call concurrently.
inline double two_core_capacity(const std::function<double()>& run_once) {
  const double solo_before = run_once();
  double a = 0.0, b = 0.0;
  std::thread other([&] { b = run_once(); });
  a = run_once();
  other.join();
  const double solo_after = run_once();
  const double solo = solo_before > solo_after ? solo_before : solo_after;
  return (a + b) / solo;
}

}  // namespace granudrag::bench
