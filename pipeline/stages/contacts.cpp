// Stage `contacts`: the contact network of a drag run's final state -- every
// open contact with its normal and tangential force (paper Eqs. 2-3), and the
// particles it joins -- for the force-chain figure and for export.
//
// The engine is rebuilt from the stored final state (positions, velocities,
// spins and tangential springs) with the forces marked stale, so that it
// evaluates every contact force at that state without advancing the springs
// (dem::Simulation's initial forces): the network is the one the run ended
// in, not one step later. No time step is taken.
//
// Invariant, checked before anything is stored: on each intruder the sum of
// its contact forces equals the engine's total contact force on it (the
// force the drag run samples), to round-off; a network that does not add up
// to the force on the body it holds is not written.
#include <cmath>
#include <stdexcept>

#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class ContactsStage final : public Stage {
 public:
  std::string name() const override { return "contacts"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "contact network of a drag run's final state: pairs, normal and tangential forces";
  }
  std::vector<std::string> upstream() const override { return {"size", "drag"}; }
  std::vector<std::string> keys() const override {
    return join_keys({scene_keys(), dynamics_keys(), {"drag.force"}});
  }

  StageResult run(const StageContext& ctx) const override {
    const io::ArtifactData& drag = ctx.input("drag");
    dem::Scene scene = scene_from(ctx, ctx.input("size"));
    dem::DynamicsParams dyn = dynamics_from(ctx, scene, drag.scalar("F_drag"));
    dem::State st = get_state(drag, "final_state");
    st.forces_valid = false;  // evaluate the forces at this state, springs as stored
    const dem::Simulation sim(scene, dyn, st);
    const std::vector<dem::ContactRecord> contacts = sim.contacts();
    const dem::State now = sim.state();
    const std::size_t n = now.size();

    std::vector<std::int64_t> ci, cj, sliding;
    std::vector<double> fn, ft, fx, fy, bx, by, overlap;
    std::vector<double> on_intruder_x, on_intruder_y;
    std::size_t first_intruder = n;
    for (std::size_t p = 0; p < n; ++p)
      if (now.kind[p] == 2) {
        first_intruder = std::min(first_intruder, p);
        on_intruder_x.push_back(0.0);
        on_intruder_y.push_back(0.0);
      }
    for (const dem::ContactRecord& c : contacts) {
      ci.push_back(c.i);
      cj.push_back(c.j);
      fn.push_back(c.fn);
      ft.push_back(c.ft);
      fx.push_back(c.fx);
      fy.push_back(c.fy);
      bx.push_back(c.branch_x);
      by.push_back(c.branch_y);
      overlap.push_back(c.overlap);
      sliding.push_back(c.sliding ? 1 : 0);
      for (std::int64_t side : {c.i, c.j}) {
        const auto s = static_cast<std::size_t>(side);
        if (s < first_intruder || now.kind[s] != 2) continue;
        const double sign = side == c.i ? 1.0 : -1.0;  // the force on i is (fx, fy)
        on_intruder_x[s - first_intruder] += sign * c.fx;
        on_intruder_y[s - first_intruder] += sign * c.fy;
      }
    }
    // The network adds up to the force on each intruder.
    std::vector<double> engine_x, engine_y;
    for (std::size_t k = 0; k < on_intruder_x.size(); ++k) {
      engine_x.push_back(sim.intruder_fx(static_cast<int>(k)));
      engine_y.push_back(sim.intruder_fy(static_cast<int>(k)));
      const double scale = std::max(1e-12, std::hypot(engine_x[k], engine_y[k]));
      const double miss =
          std::hypot(on_intruder_x[k] - engine_x[k], on_intruder_y[k] - engine_y[k]);
      if (!(miss <= 1e-9 * scale + 1e-15))
        throw std::runtime_error(
            "contacts: the contacts on intruder " + std::to_string(k) + " sum to (" +
            std::to_string(on_intruder_x[k]) + ", " + std::to_string(on_intruder_y[k]) +
            ") k_n d, the engine's force on it is (" + std::to_string(engine_x[k]) + ", " +
            std::to_string(engine_y[k]) + ")");
    }

    StageResult out;
    io::ArtifactData& d = out.data;
    d.put_scalar("lx", now.lx, "d", "box width (periodic in x)");
    d.put_scalar("ly", now.ly, "d", "distance between the wall lines");
    d.put_scalar("time", now.time, "sqrt(m/k_n)", "simulated time of the state");
    d.put_scalar("F_drag", dyn.drag_force, "k_n d", "drag force on each intruder");
    d.set_attribute("stop_reason", drag.attribute("stop_reason"));
    d.put("particles/x", now.x, "d", "particle x, wrapped into [-lx/2, lx/2)");
    d.put("particles/y", now.y, "d", "particle y");
    d.put("particles/vx", now.vx, "d/sqrt(m/k_n)", "velocity x");
    d.put("particles/vy", now.vy, "d/sqrt(m/k_n)", "velocity y");
    d.put("particles/radius", now.radius, "d", "radius");
    d.put_int("particles/kind", std::vector<std::int64_t>(now.kind.begin(), now.kind.end()), "1",
              "0 mobile, 1 wall, 2 intruder");
    d.put_int("particles/species",
              std::vector<std::int64_t>(now.species.begin(), now.species.end()), "1",
              "0 small, 1 large, 2 intruder");
    d.put_int("contacts/i", ci, "1", "particle id of the first body (an intruder is always i)");
    d.put_int("contacts/j", cj, "1", "particle id of the second body");
    d.put("contacts/fn", fn, "k_n d",
          "normal force on i from j, along n = (r_i - r_j)/|r_i - r_j| (> 0: compression)");
    d.put("contacts/ft", ft, "k_n d", "tangential force on i from j, along t = (-n_y, n_x)");
    d.put("contacts/fx", fx, "k_n d", "force on i from j, x (on j: the negative)");
    d.put("contacts/fy", fy, "k_n d", "force on i from j, y");
    d.put("contacts/branch_x", bx, "d", "r_i - r_j, x (minimum image)");
    d.put("contacts/branch_y", by, "d", "r_i - r_j, y");
    d.put("contacts/overlap", overlap, "d", "r_i + r_j - |r_i - r_j|");
    d.put_int("contacts/sliding", sliding, "1", "1 if the tangential force is at the Coulomb cap");
    d.put("intruder_fx", engine_x, "k_n d",
          "total contact force x on each intruder (= the sum over its contacts)");
    d.put("intruder_fy", engine_y, "k_n d", "total contact force y on each intruder");

    double fn_max = 0.0, fn_sum = 0.0;
    std::int64_t n_sliding = 0;
    for (std::size_t q = 0; q < fn.size(); ++q) {
      fn_max = std::max(fn_max, fn[q]);
      fn_sum += fn[q];
      n_sliding += sliding[q];
    }
    out.summary = {{"contacts", fn.size()},
                   {"sliding", n_sliding},
                   {"fn_mean", fn.empty() ? 0.0 : fn_sum / static_cast<double>(fn.size())},
                   {"fn_max", fn_max},
                   {"stop_reason", drag.attribute("stop_reason")}};
    return out;
  }
};

}  // namespace

const Stage& contacts_stage() {
  static const ContactsStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
