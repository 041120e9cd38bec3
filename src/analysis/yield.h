// Yield force search: bracket, then bisect, on a monotone black-box
// response "moves or not" of the drag force F.
//
// The search is exposed as a pure step function of the probes done so far
// (next_yield_probe), so that a pipeline can store every probe as its own
// cached simulation; the next force depends only on the *set* of probes, not
// on their order, and is a deterministic function of the options. A loop
// driver (find_yield) and a multi-seed summary (summarize_yield) sit on top.
//
// Yield definition used by the pipeline (docs/steady-state.md): a probe
// "moves" unless the drag run's stop rule or classify_drag() calls it Stuck,
// i.e. unless the intruders come to rest (less than `stuck_displacement`,
// 0.01 d, over the stuck window or the analysed window). F_Y lies in the final bracket
// (F_lo, F_hi]: F_lo is the largest force found stuck, F_hi the smallest
// force found moving.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "analysis/steady.h"

namespace granudrag::analysis {

struct YieldProbe {
  double force = 0.0;
  bool moves = false;
};

// Stuck => does not move; Creeping and Moving => moves.
bool moves(DragState state);

struct YieldSearchOptions {
  double initial_force = 0.0;     // first probe (> 0), e.g. the paper's 1.8e-2 k_n d
  double expansion_factor = 2.0;  // bracket expansion ratio (> 1), both sides
  double relative_width = 0.05;   // done when F_hi - F_lo <= relative_width * F_lo
                                  // (hence <= relative_width * F_Y)
  std::size_t max_probes = 40;
  double min_force = 0.0;         // expansion floor; 0 => initial_force * 1e-6
  double max_force = 0.0;         // expansion ceiling; 0 => initial_force * 1e6
};

enum class YieldStatus {
  Probe,         // probe `next_force` next
  Done,          // bracket [f_lo, f_hi] meets the width target
  NonMonotone,   // a stuck probe at a force >= a moving probe; [f_lo, f_hi]
                 // is then the interval of conflict (smallest moving,
                 // largest stuck) and the search stops
  BelowMinForce, // moves even at min_force: F_Y <= min_force (f_lo = 0)
  AboveMaxForce, // stuck even at max_force: F_Y > max_force (f_hi = inf)
  ProbeLimit,    // max_probes used without meeting the width target
};

const char* to_string(YieldStatus status);

struct YieldStep {
  YieldStatus status = YieldStatus::Probe;
  double next_force = 0.0;  // valid when status == Probe
  double f_lo = 0.0;        // largest stuck force so far (0 if none)
  double f_hi = 0.0;        // smallest moving force so far (inf if none)
  std::size_t probes = 0;   // number of distinct probes considered
};

// Pure step: the next force to probe, or a terminal status with the bracket.
// Rules: no probe -> initial_force. All probes stuck -> max(F) * factor.
// All moving -> min(F) / factor. Both seen -> (f_lo + f_hi) / 2 until
// f_hi - f_lo <= relative_width * f_lo. Probes with equal forces count once
// (conflicting outcomes at one force => NonMonotone).
YieldStep next_yield_probe(std::span<const YieldProbe> probes, const YieldSearchOptions& options);

struct YieldResult {
  YieldStatus status = YieldStatus::Probe;
  double f_lo = 0.0;
  double f_hi = 0.0;
  double estimate = 0.0;  // (f_lo + f_hi) / 2 when both finite, else NaN
  std::vector<YieldProbe> probes;  // in the order they were run
};

// Loop driver: calls `moves_at(F)` until the step function stops.
YieldResult find_yield(const std::function<bool(double)>& moves_at,
                       const YieldSearchOptions& options);

// Builds the result of a finished probe list (as stored by a pipeline).
YieldResult yield_result(std::span<const YieldProbe> probes, const YieldSearchOptions& options);

struct YieldSummary {
  std::size_t n = 0;           // number of Done results used
  std::size_t rejected = 0;    // results not Done (ignored)
  double mean = 0.0;           // mean of the bracket midpoints
  double std_dev = 0.0;        // sample standard deviation across seeds (n-1)
  double std_error = 0.0;      // std_dev / sqrt(n)
  double min = 0.0;
  double max = 0.0;
  double max_half_width = 0.0; // largest (f_hi - f_lo) / 2 among the seeds
};

// F_Y over several seeds (one YieldResult per seed).
YieldSummary summarize_yield(std::span<const YieldResult> results);

}  // namespace granudrag::analysis
