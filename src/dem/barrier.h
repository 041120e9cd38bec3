// The barrier between the phases of a time step (simulation.cpp).
//
// GCC's OpenMP barrier ends every wait with a futex wake-up system call,
// whether or not a thread sleeps, even in a team of one. On a virtual
// machine a system call costs about a microsecond, as much as a tenth of a
// step's work on each of two cores (N = 4000, two barriers per step). This
// barrier spins on a generation counter instead: the last thread to arrive
// bumps it, the others see it change (a central counter barrier, the
// classic one for a few threads). A team of one returns at once. A thread that has spun kSpins
// times without the generation moving sleeps on it (std::atomic::wait, a futex), so that a team
// sharing its cores with other work does not burn the time the others need; the last arrival's
// notify_all then makes a system call, only when a thread sleeps (libstdc++ counts the sleepers).
//
// Memory: every thread's writes before wait() happen before every thread's
// reads after it (the arrivals are a release sequence of read-modify-writes
// on `arrived`, the last one acquires them all and releases the new
// generation, which the waiters acquire), as at an OpenMP barrier.
#pragma once

#include <atomic>
#include <cstdint>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace granudrag::dem {

class StepBarrier {
 public:
  // Not while any thread waits.
  void reset(int threads) {
    threads_ = threads;
    arrived_.store(0, std::memory_order_relaxed);
  }

  void wait() {
    if (threads_ <= 1) return;
    const std::uint32_t gen = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == threads_ - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(gen + 1, std::memory_order_release);
      generation_.notify_all();
      return;
    }
    for (std::int64_t k = 0; k < kSpins; ++k) {
      if (generation_.load(std::memory_order_acquire) != gen) return;
#if defined(__x86_64__) || defined(__i386__)
      _mm_pause();
#endif
    }
    // Sleep until the generation moves (a futex wait; the last arrival's
    // notify_all makes a system call only when a thread sleeps).
    while (generation_.load(std::memory_order_acquire) == gen)
      generation_.wait(gen, std::memory_order_acquire);
  }

 private:
  // About 0.1-0.2 ms of pause instructions (40 ns each here): a hundred
  // times the usual wait at a step's barrier, and short enough that a team
  // sharing its cores with other work (two jobs of two threads on two
  // cores) loses little before the waiter gives its core away.
  static constexpr std::int64_t kSpins = 1 << 12;
  int threads_ = 1;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
};

}  // namespace granudrag::dem
