// The speed orderings of the reproduction report (report_detail.h): every
// comparison of two speeds uses the steady means and their standard errors;
// an ordering "holds" at a force when the difference exceeds twice its
// combined standard error, is "reversed" beyond minus twice, and is "within
// errors" between; a stuck run counts as V = 0 exactly.
#include <cmath>

#include "pipeline/report_detail.h"

namespace granudrag::pipeline::report_detail {

Order compare_speeds(const SteadyPoint& faster, const SteadyPoint& slower) {
  const double diff = faster.v - slower.v;
  const double err = std::hypot(faster.v_error, slower.v_error);
  if (faster.stuck && slower.stuck) return Order::Within;
  if (diff > 2.0 * err) return Order::Holds;
  if (diff < -2.0 * err) return Order::Reversed;
  return Order::Within;
}

// Forces classified by whether the ordering holds between every pair of

// `ordered`: series in the order of expected decreasing speed.
OrderingResult ordering(const std::vector<const Series*>& ordered) {
  std::set<double> forces;
  for (const Series* s : ordered)
    for (const auto& [f, p] : *s) forces.insert(f);
  OrderingResult r;
  for (double f : forces) {
    std::vector<const SteadyPoint*> present;
    for (const Series* s : ordered)
      if (auto it = s->find(f); it != s->end()) present.push_back(&it->second);
    if (present.size() < 2) continue;
    bool all_hold = true, any_reversed = false;
    for (std::size_t i = 0; i + 1 < present.size(); ++i) {
      const Order o = compare_speeds(*present[i], *present[i + 1]);
      all_hold = all_hold && o == Order::Holds;
      any_reversed = any_reversed || o == Order::Reversed;
    }
    (any_reversed ? r.reversed : all_hold ? r.holds : r.within).push_back(f);
  }
  return r;
}

std::string ordering_text(const OrderingResult& r) {
  std::vector<std::string> parts;
  if (!r.holds.empty()) parts.push_back("holds at F = " + force_list(r.holds));
  if (!r.within.empty()) parts.push_back("within 2σ at F = " + force_list(r.within));
  if (!r.reversed.empty()) parts.push_back("reversed at F = " + force_list(r.reversed));
  return join(parts, "; ");
}

std::string ordering_verdict(const OrderingResult& r) {
  if (!r.reversed.empty()) return "differs: reversed at F = " + force_list(r.reversed);
  if (!r.holds.empty())
    return "agrees (beyond 2σ at " + std::to_string(r.holds.size()) + " of " +
           std::to_string(r.forces()) + " forces)";
  return "not resolved (within 2σ at every force)";
}

}  // namespace granudrag::pipeline::report_detail
