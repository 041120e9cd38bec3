// StepBarrier (dem/barrier.h): no thread leaves a round before every thread
// has arrived, and what each wrote before the barrier is what the others
// read after it, round after round (the generation counter reused many
// times, and a team of one).
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "dem/barrier.h"

using granudrag::dem::StepBarrier;

namespace {

// Each thread writes round r into its slot, waits, checks every slot holds
// r, waits again (so that no thread writes r + 1 while another still
// reads). Returns the number of slots found stale, over all threads and
// rounds.
int stale_reads(int threads, int rounds) {
  StepBarrier barrier;
  barrier.reset(threads);
  std::vector<int> slot(static_cast<std::size_t>(threads) * 16, -1);  // 64 bytes apart
  std::vector<int> stale(threads, 0);
  auto body = [&](int t) {
    for (int r = 0; r < rounds; ++r) {
      slot[t * 16] = r;
      barrier.wait();
      for (int u = 0; u < threads; ++u) stale[t] += slot[u * 16] != r;
      barrier.wait();
    }
  };
  std::vector<std::thread> team;
  for (int t = 1; t < threads; ++t) team.emplace_back(body, t);
  body(0);
  for (std::thread& th : team) th.join();
  int total = 0;
  for (const int s : stale) total += s;
  return total;
}

}  // namespace

TEST(StepBarrier, EveryWriteBeforeTheBarrierIsSeenAfterIt) {
  EXPECT_EQ(stale_reads(1, 1000), 0);
  EXPECT_EQ(stale_reads(2, 20000), 0);
  // More threads than this machine has cores: the waiters yield.
  EXPECT_EQ(stale_reads(5, 300), 0);
}
