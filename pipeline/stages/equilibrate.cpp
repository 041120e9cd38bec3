// Stage `equilibrate`: DEM with F_drag = 0 from the packing until the kinetic
// energy per moving body stays below equilibrate.ke_threshold, or until
// equilibrate.max_time (dem/equilibrate.h). Records KE(t).
#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class EquilibrateStage final : public Stage {
 public:
  std::string name() const override { return "equilibrate"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "relaxation at F_drag = 0 until the kinetic energy is below threshold";
  }
  std::vector<std::string> upstream() const override { return {"size", "pack"}; }
  std::vector<std::string> keys() const override {
    return join_keys(
        {scene_keys(), dynamics_keys(), {"equilibrate.ke_threshold", "equilibrate.max_time"}});
  }

  std::vector<std::string> preflight(const io::Config& c) const override {
    return preflight_dynamics(c);
  }

  StageResult run(const StageContext& ctx) const override {
    dem::Scene scene = scene_from(ctx, ctx.input("size"));
    dem::DynamicsParams dyn = dynamics_from(ctx, scene, 0.0);
    dem::State start = get_state(ctx.input("pack"), "state");
    dem::EquilibrateParams eq;
    eq.ke_threshold = ctx.real("equilibrate.ke_threshold");
    eq.max_time = ctx.real("equilibrate.max_time");
    dem::EquilibrateResult r = dem::equilibrate(scene, dyn, start, eq, progress_of(ctx));

    StageResult out;
    put_state(out.data, "state", r.state);
    out.data.put("time", r.time, "sqrt(m/k_n)", "time since the start of the equilibration");
    out.data.put("ke_per_body", r.ke_per_body, "k_n d^2",
                 "kinetic energy per moving body (mobile disks and intruders)");
    out.data.put_scalar_int("converged", r.converged ? 1 : 0, "1",
                            "1 if the threshold was held, 0 if max_time ended it");
    out.data.put_scalar("intruder_speed_removed", r.intruder_speed_removed, "d/sqrt(m/k_n)",
                        "largest residual intruder speed set to zero at the end");
    out.data.put_scalar("dt", dyn.dt, "sqrt(m/k_n)", "time step used");
    out.summary = {{"converged", r.converged},
                   {"final_ke_per_body", r.ke_per_body.empty() ? 0.0 : r.ke_per_body.back()},
                   {"time", r.time.empty() ? 0.0 : r.time.back()},
                   {"dt", dyn.dt},
                   {"intruder_speed_removed", r.intruder_speed_removed}};
    return out;
  }
};

}  // namespace

const Stage& equilibrate_stage() {
  static const EquilibrateStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
