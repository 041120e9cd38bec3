// Stage `frames`: a drag run continued from its final state for frames.count
// frames frames.interval apart, every particle's position at each frame --
// the trajectory the drag movie is drawn from.
//
// The run starts where the drag run ended (positions, velocities, spins and
// tangential springs, so the continuation is the run's own future, not a new
// start), with the same F_drag, Eq. (1). Frame 0 is that final state; each
// later frame follows frames.interval after the one before. Positions are
// stored wrapped into the box, with each intruder's unwrapped x beside them
// so the pair's progress through the periodic box can be read off.
#include <cmath>

#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class FramesStage final : public Stage {
 public:
  std::string name() const override { return "frames"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "positions of every particle at frames.count frames after a drag run's end";
  }
  std::vector<std::string> upstream() const override { return {"size", "drag"}; }
  std::vector<std::string> keys() const override {
    return join_keys(
        {scene_keys(), dynamics_keys(), {"drag.force", "frames.count", "frames.interval"}});
  }

  StageResult run(const StageContext& ctx) const override {
    const io::ArtifactData& drag = ctx.input("drag");
    dem::Scene scene = scene_from(ctx, ctx.input("size"));
    dem::DynamicsParams dyn = dynamics_from(ctx, scene, drag.scalar("F_drag"));
    dem::Simulation sim(scene, dyn, get_state(drag, "final_state"));
    const auto count = static_cast<std::size_t>(ctx.integer("frames.count"));
    const auto steps =
        std::max<std::int64_t>(1, std::llround(ctx.real("frames.interval") / sim.dt()));

    dem::State st = sim.state();
    const std::size_t n = st.size();
    std::size_t ni = 0;
    for (std::size_t i = 0; i < n; ++i) ni += st.kind[i] == 2;
    std::vector<double> fx, fy, time, ix;
    fx.reserve(count * n);
    fy.reserve(count * n);
    const dem::Progress progress = progress_of(ctx, "frames");
    for (std::size_t f = 0; f < count; ++f) {
      if (f > 0) {
        sim.run(steps);
        st = sim.state();
      }
      fx.insert(fx.end(), st.x.begin(), st.x.end());
      fy.insert(fy.end(), st.y.begin(), st.y.end());
      time.push_back(sim.time());
      for (std::size_t k = 0; k < ni; ++k) ix.push_back(sim.intruder_x(static_cast<int>(k)));
      if (progress) progress(static_cast<std::int64_t>(f + 1), static_cast<std::int64_t>(count));
    }

    StageResult out;
    io::ArtifactData& d = out.data;
    d.put_scalar("lx", st.lx, "d", "box width (periodic in x)");
    d.put_scalar("ly", st.ly, "d", "distance between the wall lines");
    d.put_scalar("F_drag", dyn.drag_force, "k_n d", "drag force on each intruder");
    d.put_scalar("interval", static_cast<double>(steps) * sim.dt(), "sqrt(m/k_n)",
                 "time between frames");
    d.set_attribute("stop_reason", drag.attribute("stop_reason"));
    d.put("time", time, "sqrt(m/k_n)", "simulated time of each frame (the drag run's clock)");
    d.put("x", fx, "d", "particle x, wrapped into [-lx/2, lx/2) [frame, particle]", {count, n});
    d.put("y", fy, "d", "particle y [frame, particle]", {count, n});
    d.put("intruder_x", ix, "d", "unwrapped intruder centre x [frame, intruder]", {count, ni});
    d.put("radius", st.radius, "d", "radius");
    d.put_int("kind", std::vector<std::int64_t>(st.kind.begin(), st.kind.end()), "1",
              "0 mobile, 1 wall, 2 intruder");
    d.put_int("species", std::vector<std::int64_t>(st.species.begin(), st.species.end()), "1",
              "0 small, 1 large, 2 intruder");
    out.summary = {{"frames", count},
                   {"interval", static_cast<double>(steps) * sim.dt()},
                   {"intruder_advance", ni ? ix[(count - 1) * ni] - ix[0] : 0.0}};
    return out;
  }
};

}  // namespace

const Stage& frames_stage() {
  static const FramesStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
