// Stage `drag`: the intruders of the equilibrated bed pulled with F_drag
// each (paper Eq. 1), sampled every drag.sample_interval: unwrapped x,
// velocity, and the contact force on each intruder along x (resistance) and
// y (lift), averaged over the steps of each interval.
//
// Stop rule (analysis/steady.h, check_stop), evaluated every
// drag.check_interval: the run ends as soon as the steady V has a relative
// error below drag.target_rel_error (MSER-5 truncation, Sokal tau_int error,
// Geweke stationarity), or the intruders moved less than
// steady.stuck_displacement over the last steady.stuck_window (stuck: at
// rest, 0.01 d in 500 t0), or at drag.max_time; never longer than the target
// needs. A slow creep is not stuck: just above F_Y the pair may creep at
// 1e-3 d/t0 for thousands of t0 and then arrest or speed up again, and a
// cruder rule (1 d in 500 t0) called such runs stuck. A converged verdict
// counts only after drag.min_time, so that the compacted region in front of
// the intruders has had time to build up (a run that starts from rest looks
// stationary early on while it is still slowly decelerating). After the stop,
// drag.snapshot_pairs pairs of position snapshots drag.snapshot_gap apart are
// taken for the displacement figure (none by default: a figure that needs
// none gets none). The final state is stored so later stages can continue.
//
// Extend, don't restart. drag.max_time and drag.min_time are extendable
// keys: when the cache holds the same run made with a smaller max_time (and
// a min_time no larger) that ended on max_time without snapshots, the runner
// hands it over and the run continues from its final state and samples. The
// stop checks stay at the same sample counts (multiples of the check
// interval from the start), and the shorter run passed every check before
// its end without stopping under a min_time no larger than this one's, so
// none of those checks would stop this run either: the artifact is bit for
// bit the one a run from t = 0 writes (test
// ExtendingARunEqualsRunningItInOneGo).
#include <cmath>
#include <memory>

#include "analysis/steady.h"
#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class DragStage final : public Stage {
 public:
  std::string name() const override { return "drag"; }
  int version() const override { return 2; }
  std::string description() const override {
    return "intruders dragged at F_drag: x(t), V(t), resistance and lift per intruder";
  }
  std::vector<std::string> upstream() const override { return {"size", "equilibrate"}; }
  std::vector<std::string> extendable_keys() const override {
    return {"drag.max_time", "drag.min_time"};
  }
  std::vector<std::string> keys() const override {
    return join_keys(
        {scene_keys(),
         dynamics_keys(),
         {"drag.force", "drag.sample_interval", "drag.max_time", "drag.target_rel_error",
          "drag.min_time", "drag.check_interval", "drag.snapshot_pairs", "drag.snapshot_gap",
          "steady.truncation", "steady.stuck_displacement", "steady.stuck_window"}});
  }

  std::vector<std::string> preflight(const io::Config& c) const override {
    return preflight_dynamics(c);
  }

  StageResult run(const StageContext& ctx) const override {
    dem::Scene scene = scene_from(ctx, ctx.input("size"));
    dem::DynamicsParams dyn = dynamics_from(ctx, scene, ctx.real("drag.force"));
    const dem::State start = get_state(ctx.input("equilibrate"), "state");
    // The shorter run this one may continue (see the header).
    const io::ArtifactData* prev = ctx.extend_from();
    if (prev &&
        !(prev->has_attribute("stop_reason") && prev->attribute("stop_reason") == "max_time" &&
          !prev->has("snapshots/x") && prev->has("final_state/x")))
      prev = nullptr;
    auto sim_ptr = std::make_unique<dem::Simulation>(scene, dyn, start);
    const double dt = sim_ptr->dt();

    const auto every =
        std::max<std::int64_t>(1, std::llround(ctx.real("drag.sample_interval") / dt));
    const double sample_dt = static_cast<double>(every) * dt;
    const auto check_samples =
        std::max<std::int64_t>(1, std::llround(ctx.real("drag.check_interval") / sample_dt));
    const auto max_samples = static_cast<std::int64_t>(ctx.real("drag.max_time") / sample_dt);
    const auto min_samples = static_cast<std::int64_t>(ctx.real("drag.min_time") / sample_dt);
    const int n_int = sim_ptr->n_intruders();

    analysis::StopOptions stop;
    stop.target_relative_error = ctx.real("drag.target_rel_error");
    stop.stuck_window = ctx.real("steady.stuck_window");
    stop.stuck_displacement = ctx.real("steady.stuck_displacement");
    stop.steady.truncation.method = ctx.string("steady.truncation") == "chodera"
                                        ? analysis::TruncationMethod::Chodera
                                        : analysis::TruncationMethod::MSER5;

    std::vector<double> t, x, vx, fx, fy;  // x, vx, fx, fy: samples x intruders, row-major
    std::vector<double> lead_x;            // intruder 0 (the group's) position
    const double t_start = start.time;
    auto record = [&](dem::Simulation& s) {
      dem::IntruderSample smp = s.sample_intruders();
      t.push_back(smp.time - t_start);
      for (int k = 0; k < n_int; ++k) {
        x.push_back(smp.x[k]);
        vx.push_back(smp.vx[k]);
        fx.push_back(smp.fx_mean[k]);
        fy.push_back(smp.fy_mean[k]);
      }
      lead_x.push_back(smp.x[0]);
    };
    std::int64_t samples = 0;
    if (prev && prev->scalar("sample_dt") == sample_dt && prev->scalar("dt") == dt &&
        static_cast<std::int64_t>(prev->f64("time").size()) - 1 <= max_samples) {
      sim_ptr = std::make_unique<dem::Simulation>(scene, dyn, get_state(*prev, "final_state"));
      t = prev->f64("time");
      x = prev->f64("intruder_x");
      vx = prev->f64("intruder_vx");
      fx = prev->f64("intruder_fx");
      fy = prev->f64("intruder_fy");
      for (std::size_t i = 0; i < t.size(); ++i)
        lead_x.push_back(x[i * static_cast<std::size_t>(n_int)]);
      samples = static_cast<std::int64_t>(t.size()) - 1;
    } else {
      prev = nullptr;
    }
    dem::Simulation& sim = *sim_ptr;
    if (!prev) {
      sim.sample_intruders();  // resets the force average
      record(sim);
    }

    analysis::StopDecision decision;
    if (prev && samples >= max_samples) decision = analysis::check_stop(lead_x, sample_dt, stop);
    TaskProgress& progress = ctx.progress();
    while (samples < max_samples) {
      // Up to the next multiple of the check interval (a continued run may
      // start between two).
      std::int64_t chunk = std::min(check_samples - samples % check_samples, max_samples - samples);
      sim.run_sampled(chunk * every, every, record);
      samples += chunk;
      progress.update(static_cast<double>(samples) * sample_dt,
                      static_cast<double>(max_samples) * sample_dt, "t0");
      decision = analysis::check_stop(lead_x, sample_dt, stop);
      if (decision.verdict == analysis::StopVerdict::Stuck) break;
      if (decision.verdict == analysis::StopVerdict::Converged && samples >= min_samples) break;
    }
    const char* stop_reason = analysis::to_string(
        decision.verdict == analysis::StopVerdict::Converged ? analysis::RunEnd::Converged
        : decision.verdict == analysis::StopVerdict::Stuck   ? analysis::RunEnd::Stuck
                                                             : analysis::RunEnd::MaxTime);

    StageResult out;
    out.extended = prev != nullptr;
    auto& d = out.data;
    const auto n = static_cast<std::uint64_t>(t.size());
    const auto k = static_cast<std::uint64_t>(n_int);
    d.put("time", t, "sqrt(m/k_n)", "sample times since the drag started");
    d.put("intruder_x", x, "d", "unwrapped intruder centre x [sample, intruder]", {n, k});
    d.put("intruder_vx", vx, "d/sqrt(m/k_n)", "intruder velocity x [sample, intruder]", {n, k});
    d.put("intruder_fx", fx, "k_n d",
          "contact force along x on each intruder, averaged over the interval ending at the "
          "sample (resistance < 0) [sample, intruder]",
          {n, k});
    d.put("intruder_fy", fy, "k_n d",
          "contact force along y on each intruder, averaged over the interval [sample, intruder]",
          {n, k});
    d.put(
        "intruder_y",
        [&] {
          std::vector<double> ys;
          for (int i = 0; i < n_int; ++i) ys.push_back(dem::intruder_y(scene, i));
          return ys;
        }(),
        "d", "fixed y of each intruder");
    d.put_scalar("sample_dt", sample_dt, "sqrt(m/k_n)", "time between samples");
    d.put_scalar("dt", dt, "sqrt(m/k_n)", "time step");
    d.put_scalar("F_drag", dyn.drag_force, "k_n d", "drag force on each intruder");
    d.set_attribute("stop_reason", stop_reason);

    // Snapshot pairs for the displacement field (Fig. 3).
    const auto pairs = ctx.integer("drag.snapshot_pairs");
    if (pairs > 0) {
      const auto gap = std::max<std::int64_t>(1, std::llround(ctx.real("drag.snapshot_gap") / dt));
      std::vector<double> sx, sy, st;
      std::vector<double> px, py;
      for (std::int64_t p = 0; p < pairs; ++p) {
        for (int half = 0; half < 2; ++half) {
          if (half == 1) sim.run(gap);
          sim.positions(px, py);
          sx.insert(sx.end(), px.begin(), px.end());
          sy.insert(sy.end(), py.begin(), py.end());
          st.push_back(sim.time());
        }
      }
      const auto rows = static_cast<std::uint64_t>(2 * pairs);
      const auto cols = static_cast<std::uint64_t>(px.size());
      d.put("snapshots/x", sx, "d", "positions (wrapped) [snapshot, particle]; pairs 2p, 2p+1",
            {rows, cols});
      d.put("snapshots/y", sy, "d", "positions [snapshot, particle]", {rows, cols});
      d.put("snapshots/time", st, "sqrt(m/k_n)", "snapshot times");
    }
    put_state(d, "final_state", sim.state());

    out.summary = {{"stop_reason", stop_reason},
                   {"F_drag", dyn.drag_force},
                   {"duration", t.back()},
                   {"samples", t.size()},
                   {"displacement", lead_x.back() - lead_x.front()}};
    if (decision.evaluated) {
      out.summary["V_running"] = decision.velocity.mean.mean;
      out.summary["V_rel_error"] = decision.relative_error;
    }
    return out;
  }
};

}  // namespace

const Stage& drag_stage() {
  static const DragStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
