// Stage `size`: the system-size solve of the paper's Appendix A
// (model/system_size.h). Reads only the keys that enter Eq. (A.6).
#include "model/system_size.h"
#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class SizeStage final : public Stage {
 public:
  bool runs_on_submitter() const override { return true; }
  std::string name() const override { return "size"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "system size L, Lx, Ly, wall and mobile disk counts (App. A)";
  }
  std::vector<std::string> upstream() const override { return {}; }
  std::vector<std::string> keys() const override {
    return {"scene.N",          "scene.phi", "scene.aspect_ratio",
            "scene.size_ratio", "scene.D",   "scene.N_intruder"};
  }

  std::vector<std::string> preflight(const io::Config& c) const override {
    return preflight_size(c);
  }

  StageResult run(const StageContext& ctx) const override {
    model::SystemSizeInput in;
    in.N = ctx.integer("scene.N");
    in.phi = ctx.real("scene.phi");
    in.aspect_ratio = ctx.real("scene.aspect_ratio");
    in.size_ratio = ctx.real("scene.size_ratio");
    in.D = ctx.real("scene.D");
    in.N_intruder = ctx.integer("scene.N_intruder");
    model::SystemSize s = model::solve_system_size(in);

    StageResult r;
    auto& d = r.data;
    d.put_scalar("L", s.L, "d", "root of Eq. (A.6): the box is L x nu L in area");
    d.put_scalar("Lx", s.Lx, "d", "box length along x (periodic), floor(L/d) d");
    d.put_scalar("Ly", s.Ly, "d", "distance between the wall lines, nu L^2 / Lx");
    d.put_scalar_int("N_wall", s.N_wall, "1", "fixed small wall disks, 2 floor(L/d)");
    d.put_scalar_int("N_mobile", s.N_mobile, "1", "mobile disks, N - N_wall");
    d.put_scalar_int("n_small", s.n_small, "1", "mobile disks of diameter d");
    d.put_scalar_int("n_large", s.n_large, "1", "mobile disks of diameter size_ratio d");
    d.put_scalar("phi_implied", s.phi_implied, "1",
                 "packing fraction implied by the integer counts in the Lx x Ly box");
    d.put_scalar("residual", s.residual, "d^2", "left-hand side of Eq. (A.6) at L");
    r.summary = {{"L", s.L},
                 {"Lx", s.Lx},
                 {"Ly", s.Ly},
                 {"N_wall", s.N_wall},
                 {"n_small", s.n_small},
                 {"n_large", s.n_large},
                 {"phi_implied", s.phi_implied}};
    return r;
  }
};

}  // namespace

const Stage& size_stage() {
  static const SizeStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
