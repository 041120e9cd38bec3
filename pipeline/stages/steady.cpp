// Stage `steady`: the steady state of one drag run (analysis/steady.h).
//
// Transient removal by MSER-5 (White 1997; or Chodera 2016's rule, key
// steady.truncation) on the interval velocities of the intruder group, moved
// on by 10% of the run at a time while Geweke fails (Heidelberger & Welch
// 1983; at most half the run: a slow rise of a few per cent that MSER keeps),
// V = mean of the production part with its error from the integrated
// autocorrelation time (Sokal's window), the Geweke stationarity z, and the
// state:
//   stuck    the run's stop rule found the intruders at rest: they moved
//            less than steady.stuck_displacement (0.01 d) over the last
//            steady.stuck_window (500 t0), or the production window itself
//            moved less than that;
//   creeping moving, but V is not resolved from zero or decelerating;
//   moving   V resolved and stationary, or still accelerating (Geweke fails
//            upwards; such a run is moving even when the trend keeps its
//            error estimate from converging).
// Whether V is a steady speed: `steady` = 1 only when the drag run's stop
// rule converged (not stuck, not ended on drag.max_time), the state is moving
// for a steady velocity and Geweke passes on the production part; otherwise
// `quality` says why not (stuck, max_time, accelerating, decelerating,
// unresolved). V over the last quarter of the production part (`V_tail`)
// is stored beside V so a slow drift the Geweke test misses can be seen.
// The error against run length (`error_curve/`): the stop rule's reading of
// V, se(V)/V and the Geweke z on the prefixes of the run of length 500 t0,
// 500 sqrt(2) t0, ... and the whole run (analysis::error_against_length), so
// the precision each point bought with its time can be read off.
// Mean lift on each outer intruder with its error, positive = attraction
// toward the other intruder(s) (upper: -F_y, lower: +F_y); an intruder on
// the axis (one intruder, or the middle one of three) has no lift and its
// mean F_y is reported as is.
#include "analysis/steady.h"

#include <cmath>

#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class SteadyStage final : public Stage {
 public:
  bool runs_on_submitter() const override { return true; }
  std::string name() const override { return "steady"; }
  // 5: steady.stuck_window left the keys; the version enters the yield
  // searches' keys (their probes are steady tasks), so they are redone too.
  int version() const override { return 5; }
  std::string description() const override {
    return "steady speed V with error, state (stuck/creeping/moving), lift";
  }
  std::vector<std::string> upstream() const override { return {"drag"}; }
  // steady.stuck_window is the drag run's (its stop rule reads it, so it is
  // in the drag key upstream); this stage reads only the displacement
  // threshold of its own classifier.
  std::vector<std::string> keys() const override {
    return {"steady.truncation", "steady.stuck_displacement"};
  }

  StageResult run(const StageContext& ctx) const override {
    const io::ArtifactData& drag = ctx.input("drag");
    const double sample_dt = drag.scalar("sample_dt");
    const auto& shape = drag.dataset("intruder_x").shape;
    const std::size_t n = shape.at(0), k = shape.at(1);
    const auto& xs = drag.f64("intruder_x");
    const auto& fys = drag.f64("intruder_fy");
    const auto& ys = drag.f64("intruder_y");
    std::vector<double> lead(n);
    for (std::size_t i = 0; i < n; ++i) lead[i] = xs[i * k];

    analysis::SteadyOptions opt;
    opt.truncation.method = ctx.string("steady.truncation") == "chodera"
                                ? analysis::TruncationMethod::Chodera
                                : analysis::TruncationMethod::MSER5;
    std::vector<double> v = analysis::velocity_from_positions(lead, sample_dt);
    analysis::SteadyEstimate est = analysis::estimate_steady(v, opt);
    const std::size_t start = est.truncation.start;  // velocity index i covers x[i]..x[i+1]

    analysis::ClassifierOptions cls;
    cls.stuck_displacement = ctx.real("steady.stuck_displacement");
    std::span<const double> window(lead.data() + start, n - start);
    analysis::Classification c = analysis::classify_drag(window, sample_dt, cls);
    const std::string stop_reason =
        drag.has_attribute("stop_reason") ? drag.attribute("stop_reason") : "";
    const analysis::SteadyVerdict verdict =
        analysis::steady_verdict(c, est, analysis::run_end_from_string(stop_reason));
    const std::string& state = verdict.state;
    const std::string& reason = verdict.reason;
    const std::string& quality = verdict.quality;
    const bool steady = verdict.steady;

    // V over the last quarter of the production part.
    const std::size_t tail0 = start + (n - 1 - start) * 3 / 4;
    const double tail_len = static_cast<double>(n - 1 - tail0) * sample_dt;
    const double v_tail = tail_len > 0 ? (lead[n - 1] - lead[tail0]) / tail_len : std::nan("");

    StageResult out;
    auto& d = out.data;
    {
      analysis::StopOptions so;
      so.steady = opt;
      const auto curve = analysis::error_against_length(lead, sample_dt, 500.0, so);
      std::vector<double> len, vel, rel, z;
      std::vector<std::int64_t> ok;
      for (const auto& e : curve) {
        len.push_back(e.length);
        vel.push_back(e.velocity);
        rel.push_back(e.relative_error);
        z.push_back(e.geweke_z);
        ok.push_back(e.reliable ? 1 : 0);
      }
      d.put("error_curve/length", len, "sqrt(m/k_n)", "run length of the prefix");
      d.put("error_curve/V", vel, "d/sqrt(m/k_n)", "steady V of the prefix (NaN: too short)");
      d.put("error_curve/rel_error", rel, "1", "se(V)/V of the prefix, as the stop rule reads it");
      d.put("error_curve/geweke_z", z, "1", "Geweke stationarity z of the prefix");
      d.put_int("error_curve/reliable", ok, "1",
                "1 where the error's autocorrelation window converged");
    }
    d.put_scalar("V", est.mean.mean, "d/sqrt(m/k_n)", "steady speed of the intruders");
    d.put_scalar("V_error", est.mean.std_error, "d/sqrt(m/k_n)",
                 "standard error of V (integrated autocorrelation time)");
    d.put_scalar("V_ci_lo", est.mean.ci_lo, "d/sqrt(m/k_n)", "95% interval of V, lower end");
    d.put_scalar("V_ci_hi", est.mean.ci_hi, "d/sqrt(m/k_n)", "95% interval of V, upper end");
    d.put_scalar("tau_int", est.mean.tau_int * sample_dt, "sqrt(m/k_n)",
                 "integrated autocorrelation time of the interval velocity");
    d.put_scalar("transient", static_cast<double>(start) * sample_dt, "sqrt(m/k_n)",
                 "time cut as transient");
    d.put_scalar("transient_method_cut",
                 static_cast<double>(est.truncation.transient_start) * sample_dt, "sqrt(m/k_n)",
                 "the truncation method's own cut, before the stationarity steps (10% of the run "
                 "each, until Geweke passes, at most half the run)");
    d.put_scalar_int("stationarity_steps", est.truncation.stationarity_steps, "1",
                     "steps the cut moved on for stationarity");
    d.put_scalar("production", static_cast<double>(n - 1 - start) * sample_dt, "sqrt(m/k_n)",
                 "time analysed after the transient");
    d.put_scalar("geweke_z", est.stationarity.z, "1",
                 "Geweke z of the production part (> 0: decelerating)");
    d.put_scalar("displacement", c.displacement, "d", "net displacement over the production part");
    d.put_scalar("F_drag", drag.scalar("F_drag"), "k_n d", "drag force on each intruder");
    d.put_scalar("V_tail", v_tail, "d/sqrt(m/k_n)",
                 "net displacement over the last quarter of the production part / its duration");
    d.put_scalar("duration", static_cast<double>(n - 1) * sample_dt, "sqrt(m/k_n)",
                 "length of the drag run");
    d.put_scalar_int("steady", steady ? 1 : 0, "1",
                     "1 if V is a steady speed: stop rule converged, moving, Geweke |z| < 1.96");
    d.set_attribute("state", state);
    d.set_attribute("state_reason", reason);
    d.set_attribute("stop_reason", stop_reason);
    d.set_attribute("quality", quality);

    std::vector<double> lift, lift_err, fy_mean;
    for (std::size_t j = 0; j < k; ++j) {
      std::vector<double> fy(n - start);
      for (std::size_t i = start; i < n; ++i) fy[i - start] = fys[i * k + j];
      analysis::MeanEstimate raw = analysis::estimate_mean(fy);
      fy_mean.push_back(raw.mean);
      if (ys[j] == 0.0) {
        lift.push_back(std::nan(""));
        lift_err.push_back(std::nan(""));
        continue;
      }
      auto side = ys[j] > 0 ? analysis::IntruderSide::Upper : analysis::IntruderSide::Lower;
      analysis::MeanEstimate l = analysis::mean_lift(fy, side);
      lift.push_back(l.mean);
      lift_err.push_back(l.std_error);
    }
    d.put("lift", lift, "k_n d",
          "mean lift per intruder, positive = attraction toward the other intruder (NaN on the "
          "axis)");
    d.put("lift_error", lift_err, "k_n d", "standard error of the lift");
    d.put("fy_mean", fy_mean, "k_n d", "mean contact force along y per intruder");

    out.summary = {{"F_drag", drag.scalar("F_drag")},
                   {"V", est.mean.mean},
                   {"V_error", est.mean.std_error},
                   {"state", state},
                   {"reason", reason},
                   {"geweke_z", est.stationarity.z},
                   {"stop_reason", stop_reason},
                   {"quality", quality},
                   {"steady", steady},
                   {"V_tail", v_tail},
                   {"duration", static_cast<double>(n - 1) * sample_dt},
                   {"transient", static_cast<double>(start) * sample_dt}};
    if (k >= 2 && std::isfinite(lift[0])) out.summary["lift_upper"] = lift[0];
    return out;
  }
};

}  // namespace

const Stage& steady_stage() {
  static const SteadyStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
