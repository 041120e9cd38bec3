// The gather's loop exits and the branch predictor (docs/performance.md,
// "The gather of a large system").
//
// The engine's gather sums, per disk, the forces of its partner pairs (read
// through the transpose index) and of its own row, in two loops whose trip
// counts vary from disk to disk. This benchmark times that loop on synthetic
// lists of n disks whose counts follow the paper bed's contact list (counts 0
// to 6, measured at N = 4000), in three ways:
//   same list: the same list every pass, as the engine's gather sees it
//     between two draws of the contact list;
//   new lists: a list drawn anew before every pass (untimed), with the
//     same counts' distribution and size, so that no sequence of exits
//     repeats from one pass to the next;
//   slots: the branch-free form over six fixed slots per disk that the
//     engine takes above padded_gather_min_disks disks per thread.
// A predictor that has learned the sequence of exits makes the loops fast;
// the n where "same list" jumps to "new lists" is the size of sequence it
// holds.
//
//   bench_gather [passes]   (default: enough passes for 4e7 disks per size)
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

constexpr int kSlots = 6;

struct List {
  std::vector<std::int32_t> row_start, in_start, in_pair;  // as dem::HalfList
  std::vector<std::int32_t> slot;                          // n * kSlots
  std::vector<std::uint8_t> partner;                       // partner pairs among the slots
};

// Counts of own-row and partner pairs per disk of the paper bed's contact
// list (4000 disks, rotation, F_drag = 2.5e-2), 0 to 6.
const std::vector<double> kOwnCounts = {444, 975, 1287, 903, 329, 61, 1};
const std::vector<double> kPartnerCounts = {473, 1067, 1185, 807, 338, 105, 25};

// A list of n disks; its padding slot is `padding` (at least its pairs).
List make_list(int n, std::int32_t padding, std::mt19937_64& rng) {
  std::discrete_distribution<int> own(kOwnCounts.begin(), kOwnCounts.end());
  std::discrete_distribution<int> partner(kPartnerCounts.begin(), kPartnerCounts.end());
  List l;
  l.row_start.assign(n + 1, 0);
  l.in_start.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    int a = own(rng), b = partner(rng);
    if (a + b > kSlots) b = kSlots - a;  // the slots hold every pair here
    l.row_start[i + 1] = l.row_start[i] + a;
    l.in_start[i + 1] = l.in_start[i] + b;
  }
  // Partner pairs about 300 rows back (a row of the box at N = 64000), in
  // ascending slot order.
  const int pairs = l.row_start[n];
  l.in_pair.resize(l.in_start[n]);
  for (int q = 0; q < l.in_start[n]; ++q)
    l.in_pair[q] = std::clamp(q - 600, 0, std::max(pairs - 1, 0));
  l.slot.assign(static_cast<std::size_t>(n) * kSlots, std::max(padding, pairs));
  l.partner.resize(n);
  for (int i = 0; i < n; ++i) {
    int k = 0;
    for (int q = l.in_start[i]; q < l.in_start[i + 1]; ++q) l.slot[i * kSlots + k++] = l.in_pair[q];
    l.partner[i] = static_cast<std::uint8_t>(k);
    for (int p = l.row_start[i]; p < l.row_start[i + 1]; ++p) l.slot[i * kSlots + k++] = p;
  }
  return l;
}

[[gnu::noinline]] void gather_loops(int n, const List& l, const double* fx, const double* fy,
                                    double* sx_out, double* sy_out) {
  const std::int32_t* rs = l.row_start.data();
  const std::int32_t* is = l.in_start.data();
  const std::int32_t* ip = l.in_pair.data();
  for (int i = 0; i < n; ++i) {
    double sx = 0.0, sy = 0.0;
    for (int q = is[i]; q < is[i + 1]; ++q) {
      sx -= fx[ip[q]];
      sy -= fy[ip[q]];
    }
    for (int p = rs[i]; p < rs[i + 1]; ++p) {
      sx += fx[p];
      sy += fy[p];
    }
    sx_out[i] = sx;
    sy_out[i] = sy;
  }
}

// As the engine's gather_padded: (fx, fy) of a slot as one two-lane add,
// the sign bits flipped by a mask from a table for a partner pair (a - b is
// a + (-b) exactly).
using Lane2 = double __attribute__((vector_size(16)));
using Mask2 = std::int64_t __attribute__((vector_size(16)));
struct SignTable {
  Mask2 mask[kSlots + 1][kSlots];
  SignTable() {
    for (int c = 0; c <= kSlots; ++c)
      for (int k = 0; k < kSlots; ++k) {
        const std::int64_t v = k < c ? std::numeric_limits<std::int64_t>::min() : 0;
        mask[c][k] = Mask2{v, v};
      }
  }
};
const SignTable kSign;

[[gnu::noinline]] void gather_slots(int n, const List& l, const double* fx, const double* fy,
                                    double* sx_out, double* sy_out) {
  const std::int32_t* __restrict slot = l.slot.data();
  const std::uint8_t* __restrict partner = l.partner.data();
  for (int i = 0; i < n; ++i) {
    Lane2 s = {0.0, 0.0};
    const Mask2* const sign = kSign.mask[partner[i]];
#pragma GCC unroll 8
    for (int k = 0; k < kSlots; ++k) {
      const std::int32_t p = slot[i * kSlots + k];
      const Lane2 f = {fx[p], fy[p]};
      s += reinterpret_cast<Lane2>(reinterpret_cast<Mask2>(f) ^ sign[k]);
    }
    sx_out[i] = s[0];
    sy_out[i] = s[1];
  }
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  const long passes_arg = argc > 1 ? std::atol(argv[1]) : 0;
  std::printf("%8s %16s %16s %16s   [ns per disk, best pass]\n", "n", "same list", "new lists",
              "slots");
  for (const int n : {2000, 4000, 8000, 12000, 16000, 32000, 64000}) {
    std::mt19937_64 rng(2024);
    // Room for any list's pairs (at most kSlots per disk), then the padding.
    const auto pairs = static_cast<std::size_t>(n) * kSlots;
    const auto padding = static_cast<std::int32_t>(pairs);
    const List same_list = make_list(n, padding, rng);
    List list;
    std::vector<double> fx(pairs + 1), fy(pairs + 1), a(n), b(n), c(n), d(n);
    for (std::size_t p = 0; p < pairs; ++p) {
      fx[p] = std::ldexp(static_cast<double>(rng() >> 11), -53) - 0.5;
      fy[p] = std::ldexp(static_cast<double>(rng() >> 11), -53) - 0.5;
    }
    fx[pairs] = fy[pairs] = 0.0;
    const long passes = passes_arg > 0 ? passes_arg : std::max(16L, static_cast<long>(4e6 / n));
    double same = 1e30, fresh = 1e30, slots = 1e30;
    // The same list pass after pass, nothing in between; then a new list
    // before every pass.
    for (long r = 0; r < passes; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      gather_loops(n, same_list, fx.data(), fy.data(), a.data(), b.data());
      const auto t1 = std::chrono::steady_clock::now();
      if (r >= 4) same = std::min(same, seconds(t0, t1));
    }
    for (long r = 0; r < passes; ++r) {
      list = make_list(n, padding, rng);
      const auto t2 = std::chrono::steady_clock::now();
      gather_loops(n, list, fx.data(), fy.data(), a.data(), b.data());
      const auto t3 = std::chrono::steady_clock::now();
      gather_slots(n, list, fx.data(), fy.data(), c.data(), d.data());
      const auto t4 = std::chrono::steady_clock::now();
      if (r >= 4) {
        fresh = std::min(fresh, seconds(t2, t3));
        slots = std::min(slots, seconds(t3, t4));
      }
      if (std::memcmp(a.data(), c.data(), n * sizeof(double)) != 0 ||
          std::memcmp(b.data(), d.data(), n * sizeof(double)) != 0) {
        std::fprintf(stderr, "bench_gather: the two forms differ at n = %d\n", n);
        return 1;
      }
    }
    std::printf("%8d %16.2f %16.2f %16.2f\n", n, 1e9 * same / n, 1e9 * fresh / n, 1e9 * slots / n);
    std::fflush(stdout);
  }
  return 0;
}
