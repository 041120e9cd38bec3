// The reproduction report's parts that are not the builder (report.cpp):
// the paper's numbers, number text (report_text.cpp), the speed orderings
// (report_orderings.cpp); the cost accounting and the writers have their own
// files (report_cost.cpp, report_write.cpp) behind report.h. Private to the
// report's files.
#pragma once

#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "pipeline/dem_bridge.h"
#include "pipeline/graph.h"
#include "pipeline/stage.h"

namespace granudrag::pipeline::report_detail {

// The paper's numbers (kubota-ishikawa-takada-two-intruders.tex).
inline constexpr double kPaperLTruncated =
    62.65;                                 // App. A: "L/d = 62.65..." (digits cut, not rounded)
inline constexpr double kPaperLx = 62.0;   // App. A, d
inline constexpr double kPaperLy = 94.96;  // App. A, d
inline constexpr double kPaperRestitution = 4.3e-2;  // Sec. 2: e_n = e_t = 4.3e-2
inline constexpr double kPaperYieldForce = 1.8e-2;   // Sec. 3.1: F_Y = 1.8e-2 k_n d at mu_b = 0.2
inline constexpr double kPaperYieldRatio = 9.2e2;    // Fig. 4, Sec. 4: F_Y = 9.2e2 mu_b m g
inline constexpr double kPaperYieldMuB = 0.2;        // the mu_b of the stated F_Y
inline constexpr double kPaperYieldDelta = 15.0;     // d, Fig. 4 is at Delta = 15d
inline constexpr int kPaperN = 4000;                 // App. A: all disks, wall disks included

// A task of the report that needs no artifact of its own: lets the report
// read the dynamics keys through StageContext (and so through dynamics_from,
// the same code the DEM stages use).
class ReportContextStage final : public Stage {
 public:
  std::string name() const override { return "report"; }
  int version() const override { return 1; }
  std::string description() const override { return "the reproduction report (not a stage)"; }
  std::vector<std::string> upstream() const override { return {}; }
  std::vector<std::string> keys() const override { return dynamics_keys(); }
  StageResult run(const StageContext&) const override {
    throw std::logic_error("the report context stage does not run");
  }
};

inline constexpr const char* kLiftNote =
    "Lift: positive = attraction toward the other intruder. Stuck pair: `lift/direct` of the "
    "stress_fields fit artifact (contact forces on each intruder averaged over the frames and "
    "the static seeds; ± the standard error over seeds from `lift/direct_seed`), the setting "
    "of the paper's Fig. 9; beside it `lift/surface`, the same force as the integral of the "
    "surface stresses fed to the fit (the contact tractions through their order-8 series, "
    "no error stored). Moving pair: the `lift` of every moving steady run of fig2_delta and "
    "fig2_phi, each intruder counted when |lift| exceeds 2 of its standard errors.";

class NullProgress final : public TaskProgress {
 public:
  void update(double, double, const std::string&) override {}
  void note(const std::string&) override {}
};

// ---- number text (report_text.cpp) ----
// v to `digits` significant digits (%g).
std::string sig(double v, int digits = 3);
// The same with an explicit sign.
std::string signed_sig(double v, int digits = 2);
std::string fixed(double v, int decimals);
std::string plus_minus(double v, double e, int digits = 3);
// A relative difference as a signed percentage.
std::string percent(double relative);
std::string join(const std::vector<std::string>& parts, const std::string& sep);
std::string force_list(const std::vector<double>& forces);
// "agrees" when [lo, hi] reaches the paper's value within its printed
// tolerance, else "differs by +x%"; "not resolved" for NaN.
std::string numeric_verdict(double ours, double lo, double hi, double paper,
                            double paper_tolerance);

// ---- speeds (report_orderings.cpp) ----
struct SteadyPoint {
  const Task* task = nullptr;
  int n_intruder = 2;
  double delta = 0, phi = 0, force = 0;
  double v = 0, v_error = 0;  // V as drawn: 0 +- 0 for a stuck run
  bool stuck = false;
  bool steady = false;  // the steady stage's quality: converged and stationary
  std::string quality;  // that quality in words (steady, max_time, accelerating, ...)
  double duration = 0;  // run length, t0
  std::vector<double> lift, lift_error;
};

// (N_intruder, Delta, phi): one F-V series, as the figures group them.
using SeriesKey = std::tuple<int, double, double>;
using Series = std::map<double, SteadyPoint>;  // by force

enum class Order { Holds, Reversed, Within };

// Forces classified by whether the ordering holds between every pair of
// neighbouring series present at that force.
struct OrderingResult {
  std::vector<double> holds, reversed, within;
  int forces() const { return static_cast<int>(holds.size() + reversed.size() + within.size()); }
};

// Whether `faster` is faster than `slower` beyond twice their combined
// standard error (Holds), slower beyond it (Reversed), or neither.
Order compare_speeds(const SteadyPoint& faster, const SteadyPoint& slower);
// `ordered`: series in the order of expected decreasing speed.
OrderingResult ordering(const std::vector<const Series*>& ordered);
std::string ordering_text(const OrderingResult& r);
std::string ordering_verdict(const OrderingResult& r);

}  // namespace granudrag::pipeline::report_detail
