// The threads' shares (design essay in simulation.cpp): contiguous ranges
// of rows and of disks, weighted by how fast each thread did each kind of
// work, so that both barriers of a step wait least; which thread does what
// changes no bit of any result.
#include "dem/simulation_impl.h"

namespace granudrag::dem {

namespace {

// Cuts [0, n) into nt contiguous shares, share t worth weight[t] / sum of
// the weights of the total work (work(i) units for item i); the work of
// each share goes to share_work.
template <class Work>
void cut_shares(std::int32_t n, int nt, const std::vector<double>& weight, Work&& work,
                std::vector<std::int32_t>& share, std::vector<std::int64_t>& share_work) {
  share.assign(static_cast<std::size_t>(nt) + 1, n);
  share[0] = 0;
  double wsum = 0.0;
  for (const double w : weight) wsum += w;
  std::int64_t total = 0;
  for (std::int32_t i = 0; i < n; ++i) total += work(i);
  std::int64_t done = 0;
  double target = static_cast<double>(total) * weight[0] / wsum;
  int t = 1;
  for (std::int32_t i = 0; i < n && t < nt; ++i) {
    done += work(i);
    while (t < nt && static_cast<double>(done) >= target) {
      share[t] = i + 1;
      target += static_cast<double>(total) * weight[t] / wsum;
      ++t;
    }
  }
  share_work.assign(static_cast<std::size_t>(nt), 0);
  for (int u = 0; u < nt; ++u)
    for (std::int32_t i = share[u]; i < share[u + 1]; ++i) share_work[u] += work(i);
}

// The weight of each thread in the next cut: its rate, done[t] work units
// in busy[t] seconds (measured[t]: over enough steps to count; else the
// old rate stands), entering a running mean (half the old value, half the
// new). A thread not yet measured counts as the mean of those that are,
// and no weight falls below a fifth of the mean, so that a thread stalled
// once by the host keeps a share. All equal before any measurement.
template <class Timing>
std::vector<double> share_weights(int nt, Timing& timing, const std::vector<double>& done,
                                  const std::vector<double>& busy,
                                  const std::vector<char>& measured_now) {
  if (timing.rate.size() != static_cast<std::size_t>(nt)) timing.rate.assign(nt, 0.0);
  for (int t = 0; t < nt; ++t)
    if (measured_now[t] && busy[t] > 0.0 && done[t] > 0.0) {
      const double rate = done[t] / busy[t];
      timing.rate[t] = timing.rate[t] > 0.0 ? 0.5 * (timing.rate[t] + rate) : rate;
    }
  double sum = 0.0;
  int measured = 0;
  for (const double r : timing.rate)
    if (r > 0.0) {
      sum += r;
      ++measured;
    }
  std::vector<double> weight(nt, 1.0);
  if (measured > 0) {
    const double mean = sum / measured;
    for (int t = 0; t < nt; ++t)
      weight[t] = std::max(timing.rate[t] > 0.0 ? timing.rate[t] : mean, 0.2 * mean);
  }
  return weight;
}

}  // namespace

// The threads' shares: contiguous ranges of rows (their pairs, and the
// intruder contacts of those disks: phases C + D, between the two
// barriers) and of disks (their gather and kick, and the next step's kick
// and drift: phases E and A, from the second barrier to the first). The two
// phases are balanced apart, since a thread waits at each barrier for the
// slowest. A row's work is its number of pairs; a disk's is its pairs (the
// gather reads each pair's force once at each end) plus kDiskWork for the
// kicks of a mobile disk. Ids follow the packer's spatial order, so a share
// is a band of the box and the two kinds of share of a thread nearly
// coincide: a thread reads and writes mostly its own disks, and only the
// pairs across a band's edge (and the intruder contacts there) move data
// between cores.
//
// The shares are weighted by how fast each thread did each kind of work
// since they were last set (busy time per work unit, as LAMMPS's `balance
// weight time`): the cores of a virtual machine are not equally fast, nor
// is one core from one second to the next, and the last thread also moves
// the intruders. With equal shares a step waits for the slowest thread.
// The first shares, before any thread is timed, are equal. Which thread
// does what changes no bit of any result (only the timing depends on the
// clock): each pair's force and each disk's sum are computed the same way
// by whichever thread.
void Simulation::Impl::compute_shares(int nt) {
  constexpr std::int64_t kDiskWork = 2;
  if (nt == 1 || near.row_start.size() != static_cast<std::size_t>(n) + 1) {
    share.assign(static_cast<std::size_t>(nt) + 1, n);
    share[0] = 0;
    disk_share = share;
    row_timing.work.assign(nt, 0);
    disk_timing.work.assign(nt, 0);
    return;
  }
  // A thread's rates are taken once it has been timed over kMinSteps
  // steps, which may span several cuts when the lists are built often.
  constexpr std::int64_t kMinSteps = 16;
  std::vector<double> busy_rows(nt, 0.0), busy_disks(nt, 0.0), done_rows(nt, 0.0),
      done_disks(nt, 0.0);
  std::vector<char> measured(nt, 0);
  for (int t = 0; t < nt && t < static_cast<int>(slots.size()); ++t) {
    ThreadSlot& sl = slots[t];
    if (sl.timed_steps < kMinSteps) continue;
    measured[t] = 1;
    busy_rows[t] = sl.busy_rows;
    busy_disks[t] = sl.busy_disks;
    done_rows[t] = sl.done_rows;
    done_disks[t] = sl.done_disks;
    sl.busy_rows = sl.busy_disks = sl.done_rows = sl.done_disks = 0.0;
    sl.timed_steps = 0;
  }
  const std::int32_t* rs = near.row_start.data();
  const std::int32_t* is = near.in_start.data();
  const std::int32_t* fs = far.row_start.data();
  cut_shares(
      n, nt, share_weights(nt, row_timing, done_rows, busy_rows, measured),
      [&](std::int32_t i) -> std::int64_t { return rs[i + 1] - rs[i] + fs[i + 1] - fs[i]; }, share,
      row_timing.work);
  cut_shares(
      n, nt, share_weights(nt, disk_timing, done_disks, busy_disks, measured),
      [&](std::int32_t i) -> std::int64_t {
        return rs[i + 1] - rs[i] + is[i + 1] - is[i] + (i < n_mobile ? kDiskWork : 0);
      },
      disk_share, disk_timing.work);
}

}  // namespace granudrag::dem
