// Stage `pack`: random placement of the mobile disks around the intruders at
// the packing fraction of the size stage, overlaps removed by FIRE until the
// largest is at most pack.max_overlap (dem/pack.h). Depends only on the
// geometry and the seed: changing a contact or friction parameter never
// repacks.
#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class PackStage final : public Stage {
 public:
  std::string name() const override { return "pack"; }
  int version() const override { return 1; }
  std::string description() const override {
    return "random packing around the intruders, overlaps removed by FIRE";
  }
  std::vector<std::string> upstream() const override { return {"size"}; }
  std::vector<std::string> keys() const override {
    return join_keys({scene_keys(), {"pack.seed", "pack.max_overlap"}});
  }

  std::vector<std::string> preflight(const io::Config& c) const override {
    return preflight_scene(c);
  }

  StageResult run(const StageContext& ctx) const override {
    const io::ArtifactData& size = ctx.input("size");
    dem::Scene scene = scene_from(ctx, size);
    dem::PackParams pp;
    pp.max_overlap = ctx.real("pack.max_overlap");
    pp.target_phi = size.scalar("phi_implied");
    auto seed = static_cast<std::uint64_t>(ctx.integer("pack.seed"));
    dem::PackResult r = dem::pack(scene, pp, seed, progress_of(ctx, "iterations"));

    StageResult out;
    put_state(out.data, "state", r.state);
    out.data.put_scalar("phi", r.phi, "1", "achieved packing fraction (App. A definition)");
    out.data.put_scalar("max_overlap", r.max_overlap, "d", "largest overlap left");
    out.data.put_scalar_int("iterations", r.iterations, "1", "FIRE iterations");
    out.summary = {{"phi", r.phi},
                   {"max_overlap", r.max_overlap},
                   {"iterations", r.iterations},
                   {"particles", r.state.size()}};
    return out;
  }
};

}  // namespace

const Stage& pack_stage() {
  static const PackStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
