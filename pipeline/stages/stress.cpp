// Stage `stress`: time-averaged coarse-grained stress around the intruders
// below yield (paper Sec. 3.2), over several packings, from a bed at rest,
// and the surface stresses that feed the Airy fit.
//
// Seeds. For each of stress.seeds seeds (pack.seed + i, each with its whole
// pack -> equilibrate -> drag chain, see inputs()), the DEM continues from
// the final state of that seed's drag run with F_drag still applied.
//
// A static scene (settle, then hold). The averaging window is stress.frames
// frames stress.frame_interval apart. The seed first settles in windows of
// that length until one window holds still (every intruder moves less than
// stress.drift_tolerance over it); then the frames are taken over the next
// window, and its drift is measured. A window that moved sends the seed back
// to settling. A seed that has not held still within stress.settle_max_time
// of settling is reported as creeping (seed/static = 0) and left out of every
// average; a run in which no seed comes to rest fails with that diagnostic
// and writes no artifact. (settle_max_time = 0: the frames are taken at once
// and only checked.)
//
// Bulk field (analysis/coarse_grain.h):
//   sigma_ab(r) = sum_i m v'_a v'_b phi(r - r_i)
//               + sum_contacts r_ij,a f_ij,b int_0^1 phi(r - r_i + s r_ij) ds,
// compression positive (the paper's sign), kinetic part relative to the
// local mean velocity V = p/rho (stress.kinetic = fluctuation) or with v
// itself (full, the paper's literal formula). Kernel (stress.kernel):
//   gauss_exp  phi = exp(-r^2/w^2)/(pi w^2) (Zhang et al. 2010; default),
//   gauss_sd   phi = exp(-r^2/(2 w^2))/(2 pi w^2) (w = per-axis std dev),
// w = stress.width (paper: 2d), cut off at stress.cutoff w.
// Contacts with an intruder (stress.intruder_bond = contact_point, default)
// are integrated along the segment from the disk centre to the contact point
// r_j + (r_j radius - overlap/2) n only, so the field outside the intruder is
// the stress of the granular material loaded at the intruder surface;
// `centre` integrates the whole branch vector to the intruder centre.
//
// Coordinates: every frame is shifted in x so that the intruders sit at
// x = 0, wrapped periodically in x; intruder centres then are (0, -+Delta/2)
// as in analysis/bipolar.h. The grid spans the periodic width and y in
// [-(Ly/2 + r_c), Ly/2 + r_c] (the kernel support beyond the wall lines), so
// that its sum is the domain integral.
//
// Check (stored under check/): the domain integral of the coarse-grained
// stress over the box area A = Lx Ly, plus the part of the intruder
// branches that the contact-point segments leave out (sum (r_I - c) f_I,
// the intruders' interior), equals the box average of paper Eq. (6),
// (1/A) sum_i (m v v + 1/2 sum_j r_ij F_ij), over the same frames. The
// contact parts agree to the kernel truncation (exp(-cutoff^2) for
// gauss_exp); the kinetic parts only up to the mean-flow term rho V V when
// the fluctuation is used (negligible at rest).
//
// Surface stresses (analysis/surface_traction.h), at stress.surface_angles
// nodes vartheta_k = -pi + (k + 1/2) 2 pi / K on each intruder surface:
//  * sigma_rho_rho and sigma_rho_vartheta from the contact forces on the
//    intruder, spread along the arc with the kernel of width
//    stress.surface_width (the boundary interaction term of Weinhart et al.
//    2012). Their integral over the surface is the summed contact force on
//    the intruder, per frame; checked here to 1e-9 on every seed.
//  * sigma_vartheta_vartheta from the bulk field on the ring
//    stress.surface_offset outside the surface, divided by the kernel's
//    material fraction there; the same on a ring at twice the offset gives
//    the spread of that estimate.
// The lower intruder is stored mirrored onto the upper surface (y -> -y),
// so both are fitted with the same matrix.
//
// Rings (diagnostic, rings/): the traction -oint sigma . n ds of the bulk
// field on rings 0.25 ... 5 d outside each surface. It recovers of the
// contact force only the share of the kernel around the contact points that
// lies inside the ring, which is why the surface stresses do not come from
// it.
//
// Seed averages are plain means over the static seeds; errors are standard
// errors over them (sample std / sqrt(n), zero for one seed). Direct forces:
// the sum of the contact forces on each intruder averaged over the frames,
// the lift (positive = attraction toward the other intruder: upper -F_y,
// lower +F_y) and each intruder's share of the x load.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "analysis/bipolar.h"
#include "analysis/coarse_grain.h"
#include "analysis/surface_traction.h"
#include "pipeline/dem_bridge.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

using analysis::CartesianPoint;
using analysis::CoarseGrainedField;
using analysis::CoarseGrainer;
using analysis::CoarseGrainParams;
using analysis::PlaneForce;
using analysis::SurfaceContact;
using analysis::SurfaceTraction;

double wrap(double x, double lx) {
  return x - lx * std::floor((x + 0.5 * lx) / lx);
}

// Ring offsets from the surface: [0] the sigma_vartheta_vartheta ring,
// [1] twice it, then the diagnostic rings.
std::vector<double> ring_offsets(double offset) {
  return {offset, 2.0 * offset, 0.25, 0.5, 1.0, 2.0, 3.0, 5.0};
}
constexpr std::size_t kFirstDiagnosticRing = 2;

struct SeedOutput {
  CoarseGrainedField grid, rings;  // rings: [intruder (0 lower, 1 upper)][ring][angle]
  std::vector<double> eq6, eq6_contact, interior;  // frame-averaged sums xx, xy, yx, yy
  std::array<PlaneForce, 2> direct;  // contact force per intruder [lower, upper], physical frame
  std::array<SurfaceTraction, 2> traction;   // [lower mirrored onto the upper surface, upper]
  std::array<PlaneForce, 2> traction_force;  // node sum of t ds, physical frame
};

struct SeedStatus {
  std::int64_t pack_seed = 0;
  bool is_static = false;
  double drift = 0.0;        // largest intruder displacement over the last averaging window, d
  double settle_time = 0.0;  // settling before it, t0
  std::int64_t windows = 0;  // averaging windows tried
  double end_speed = 0.0;    // |V| of the upper intruder at the end, d/t0
};

class StressStage final : public Stage {
 public:
  std::string name() const override { return "stress"; }
  int version() const override { return 3; }
  std::string description() const override {
    return "coarse-grained stress fields of a bed at rest and the intruder surface stresses "
           "(tractions "
           "from the contact forces), averaged over frames and static seeds, with the Eq. (6) "
           "domain "
           "check, the traction balance and the direct intruder forces";
  }
  std::vector<std::string> upstream() const override { return {"size", "drag"}; }
  std::vector<StageInput> inputs(const io::Config& config) const override {
    std::vector<StageInput> out = {{"size", "size", {}}};
    const std::int64_t base = config.integer("pack.seed");
    const std::int64_t n = config.integer("stress.seeds");
    for (std::int64_t i = 0; i < n; ++i)
      out.push_back({seed_input(i), "drag", {{"pack.seed", io::Value{base + i}}}});
    return out;
  }
  std::vector<std::string> keys() const override {
    return join_keys(
        {scene_keys(),
         dynamics_keys(),
         {"pack.seed", "stress.seeds", "stress.frames", "stress.frame_interval", "stress.kernel",
          "stress.width", "stress.cutoff", "stress.kinetic", "stress.intruder_bond",
          "stress.grid_spacing", "stress.surface_angles", "stress.surface_offset",
          "stress.surface_width", "stress.drift_tolerance", "stress.settle_max_time"}});
  }

  static std::string seed_input(std::int64_t i) { return "drag_seed" + std::to_string(i); }

  StageResult run(const StageContext& ctx) const override {
    const dem::Scene scene = scene_from(ctx, ctx.input("size"));
    if (scene.n_intruders != 2)
      throw std::invalid_argument("stress: the bipolar analysis needs scene.N_intruder = 2, not " +
                                  std::to_string(scene.n_intruders));
    const double lx = scene.lx, ly = scene.ly, area = lx * ly;
    const double D = scene.intruder_diameter, Delta = scene.intruder_spacing;
    const analysis::Bipolar geo(Delta, D);

    // Kernel.
    const double w = ctx.real("stress.width");
    const bool sd = ctx.string("stress.kernel") == "gauss_sd";
    CoarseGrainParams cp;
    cp.w = sd ? std::numbers::sqrt2 * w : w;
    const double rc = ctx.real("stress.cutoff") * w;
    cp.cutoff = rc / cp.w;
    cp.Lx = lx;
    cp.subtract_mean_velocity = ctx.string("stress.kinetic") == "fluctuation";
    if (!(rc < 0.5 * lx))
      throw std::invalid_argument("stress: kernel cut-off " + std::to_string(rc) +
                                  " d must be below Lx/2 = " + std::to_string(0.5 * lx) + " d");
    const bool to_contact_point = ctx.string("stress.intruder_bond") == "contact_point";

    // Grid covering the box and the kernel support beyond the walls.
    const analysis::Grid2D grid =
        analysis::stress_grid(lx, ly, ctx.real("stress.grid_spacing"), rc);

    // Surface nodes (uniform in vartheta) and the rings on the same rays.
    const auto K = static_cast<int>(ctx.integer("stress.surface_angles"));
    const analysis::SurfaceNodes nodes = analysis::surface_nodes(geo, K);
    const std::vector<double>& theta = nodes.theta;
    const double arc_w = ctx.real("stress.surface_width");
    const int refine = analysis::traction_refinement(geo, K, arc_w);
    const analysis::SurfaceNodes fine = analysis::surface_nodes(geo, K * refine);
    const std::size_t nf = fine.size();
    const auto nk = static_cast<std::size_t>(K);
    const double offset = ctx.real("stress.surface_offset");
    const std::vector<double> offsets = ring_offsets(offset);
    const std::size_t n_rings = offsets.size();
    std::vector<CartesianPoint> ring_pts;  // [intruder][ring][angle]
    for (int up = 0; up < 2; ++up)
      for (double o : offsets) {
        const auto p = analysis::surface_ring_points(geo, theta, o, up == 1);
        ring_pts.insert(ring_pts.end(), p.begin(), p.end());
      }
    auto ring_at = [&](int up, std::size_t r, std::size_t k) {
      return (up * n_rings + r) * nk + k;
    };

    const auto n_seeds = ctx.integer("stress.seeds");
    const auto frames = ctx.integer("stress.frames");
    const double tol = ctx.real("stress.drift_tolerance");
    const double settle_max = ctx.real("stress.settle_max_time");
    const double F_drag = ctx.input(seed_input(0)).scalar("F_drag");
    const dem::DynamicsParams dyn = dynamics_from(ctx, scene, F_drag);

    std::vector<SeedOutput> seeds;  // static seeds only
    std::vector<SeedStatus> status;
    std::vector<std::string> stop_reasons;
    std::int64_t steps_per_frame = 0;
    for (std::int64_t s = 0; s < n_seeds; ++s) {
      const io::ArtifactData& drag = ctx.input(seed_input(s));
      if (drag.scalar("F_drag") != F_drag)
        throw std::logic_error("stress: seeds with different F_drag");
      stop_reasons.push_back(drag.attribute("stop_reason"));
      dem::Simulation sim(scene, dyn, get_state(drag, "final_state"));
      steps_per_frame =
          std::max<std::int64_t>(1, std::llround(ctx.real("stress.frame_interval") / sim.dt()));
      const double window_time = static_cast<double>(frames * steps_per_frame) * sim.dt();

      SeedStatus st_seed;
      st_seed.pack_seed = ctx.integer("pack.seed") + s;
      auto positions = [&] { return std::array<double, 2>{sim.intruder_x(0), sim.intruder_x(1)}; };
      auto moved = [](const std::array<double, 2>& a, const std::array<double, 2>& b) {
        return std::max(std::fabs(b[0] - a[0]), std::fabs(b[1] - a[1]));
      };
      // One settling window: does it hold still?
      auto hold_window = [&] {
        const auto x0 = positions();
        sim.run(frames * steps_per_frame);
        st_seed.settle_time += window_time;
        return moved(x0, positions()) <= tol;
      };

      // The frames of one averaging window, and the window's drift.
      auto average_window = [&] {
        SeedOutput o;
        CoarseGrainer field = CoarseGrainer::on_grid(grid, cp);
        CoarseGrainer rings(ring_pts, cp);
        std::array<SurfaceTraction, 2> tr;
        for (auto& t : tr) {
          t.tx.assign(nf, 0.0);
          t.ty.assign(nf, 0.0);
        }
        o.eq6.assign(4, 0.0);
        o.eq6_contact.assign(4, 0.0);
        o.interior.assign(4, 0.0);
        const auto x_start = positions();
        std::vector<double> px, py;
        for (std::int64_t fr = 0; fr < frames; ++fr) {
          sim.run(steps_per_frame);
          const dem::State st = sim.state();
          const std::vector<dem::ContactRecord> contacts = sim.contacts();
          const std::size_t n = st.size();
          const std::size_t up = n - 1;  // intruders last: id n-2 at -Delta/2, n-1 at +Delta/2
          const double shift = st.x[up];
          px.resize(n);
          py = st.y;
          for (std::size_t i = 0; i < n; ++i) px[i] = wrap(st.x[i] - shift, lx);
          for (std::size_t i = 0; i < n; ++i) {
            const double m = st.mass[i];
            o.eq6[0] += m * st.vx[i] * st.vx[i];
            o.eq6[1] += m * st.vx[i] * st.vy[i];
            o.eq6[2] += m * st.vy[i] * st.vx[i];
            o.eq6[3] += m * st.vy[i] * st.vy[i];
          }
          for (const dem::ContactRecord& c : contacts) {
            const double t4[4] = {c.branch_x * c.fx, c.branch_x * c.fy, c.branch_y * c.fx,
                                  c.branch_y * c.fy};
            for (int q = 0; q < 4; ++q) {
              o.eq6[q] += t4[q];
              o.eq6_contact[q] += t4[q];
            }
          }
          std::array<double, 4> inside = {0.0, 0.0, 0.0, 0.0};
          const std::vector<analysis::Contact> cg =
              coarse_grain_contacts(st, contacts, to_contact_point, &inside);
          for (int q = 0; q < 4; ++q) o.interior[q] += inside[q];
          analysis::ParticleArrays P{px, py, st.vx, st.vy, st.mass};
          field.add_frame(P, cg);
          rings.add_frame(P, cg);
          // Surface tractions from the contact forces on each intruder.
          const auto on = intruder_surface_contacts(st, contacts, 2);
          for (int k = 0; k < 2; ++k) {
            const PlaneForce f = analysis::contact_force_sum(on[k]);
            o.direct[k].x += f.x;
            o.direct[k].y += f.y;
            const SurfaceTraction t = analysis::surface_traction(
                fine, k == 1 ? on[k] : analysis::mirror_to_upper(on[k]), arc_w);
            for (std::size_t q = 0; q < nf; ++q) {
              tr[k].tx[q] += t.tx[q];
              tr[k].ty[q] += t.ty[q];
            }
          }
          ctx.progress().update(static_cast<double>(s * frames + fr + 1),
                                static_cast<double>(n_seeds * frames), "frames");
        }
        const double inv = 1.0 / static_cast<double>(frames);
        for (auto* v : {&o.eq6, &o.eq6_contact, &o.interior})
          for (double& x : *v) x *= inv;
        for (int k = 0; k < 2; ++k) {
          o.direct[k].x *= inv;
          o.direct[k].y *= inv;
          for (std::size_t q = 0; q < nf; ++q) {
            tr[k].tx[q] *= inv;
            tr[k].ty[q] *= inv;
          }
          PlaneForce f = analysis::traction_force(fine, tr[k]);
          if (k == 0) f.y = -f.y;  // back from the mirror
          o.traction_force[k] = f;
        }
        o.traction = std::move(tr);
        st_seed.drift = moved(x_start, positions());
        o.grid = field.mean();
        o.rings = rings.mean();
        return o;
      };

      SeedOutput out;
      bool held = settle_max <= 0.0;
      for (;;) {
        while (!held && st_seed.settle_time + window_time <= settle_max * (1.0 + 1e-12)) {
          held = hold_window();
          ctx.progress().update(static_cast<double>(s * frames),
                                static_cast<double>(n_seeds * frames), "frames (settling)");
        }
        if (!held) break;
        // The averaging window.
        out = average_window();
        ++st_seed.windows;
        if (st_seed.drift <= tol) {
          st_seed.is_static = true;
          break;
        }
        // It moved: back to settling (the window counts as settling time).
        st_seed.settle_time += window_time;
        held = false;
        if (settle_max <= 0.0) break;
      }
      st_seed.end_speed = std::fabs(sim.intruder_vx(1));
      if (st_seed.is_static) {
        // The invariant the surface stresses are built on: their integral is
        // the contact force on each intruder.
        for (int k = 0; k < 2; ++k) {
          const double scale = std::hypot(out.direct[k].x, out.direct[k].y);
          const double err = std::hypot(out.traction_force[k].x - out.direct[k].x,
                                        out.traction_force[k].y - out.direct[k].y);
          if (!(err <= 1e-9 * scale + 1e-15)) {
            std::ostringstream m;
            m << "stress: the surface traction of intruder " << k << " (seed " << st_seed.pack_seed
              << ") integrates to (" << out.traction_force[k].x << ", " << out.traction_force[k].y
              << ") k_n d, not to its contact force (" << out.direct[k].x << ", " << out.direct[k].y
              << ")";
            throw std::logic_error(m.str());
          }
        }
        seeds.push_back(std::move(out));
      }
      status.push_back(st_seed);
    }
    if (seeds.empty()) {
      std::ostringstream m;
      m << "stress: no seed came to rest: over every averaging window of "
        << static_cast<double>(frames * steps_per_frame) * dyn.dt
        << " t0 an intruder moved more than "
        << "stress.drift_tolerance = " << tol << " d within stress.settle_max_time = " << settle_max
        << " t0 of settling (drift of the last window per seed:";
      for (const auto& q : status) m << " " << q.drift;
      m << " d; F_drag = " << F_drag << " k_n d may be at or above yield)";
      throw std::runtime_error(m.str());
    }
    StageResult result;
    io::ArtifactData& d = result.data;
    const auto n_static = static_cast<std::int64_t>(seeds.size());
    const auto ns = static_cast<std::uint64_t>(n_static);
    const auto nx = static_cast<std::uint64_t>(grid.nx), ny = static_cast<std::uint64_t>(grid.ny);
    const auto nk64 = static_cast<std::uint64_t>(K);

    // Geometry and run description.
    d.put_scalar("Delta", Delta, "d", "centre-to-centre distance of the intruders");
    d.put_scalar("D", D, "d", "intruder diameter");
    d.put_scalar("a", geo.a(), "d", "bipolar focal half-distance sqrt(Delta^2 - D^2)/2");
    d.put_scalar("Lx", lx, "d", "box width (periodic in x)");
    d.put_scalar("Ly", ly, "d", "distance between the wall lines");
    d.put_scalar("F_drag", F_drag, "k_n d",
                 "drag force on each intruder, kept on during the frames");
    d.put_scalar("kernel_w", cp.w, "d",
                 "width of the library kernel exp(-r^2/w^2)/(pi w^2) actually used");
    d.put_scalar("kernel_cutoff", rc, "d", "kernel cut-off radius");
    d.put_scalar("frame_dt", static_cast<double>(steps_per_frame) * dyn.dt, "sqrt(m/k_n)",
                 "time between frames");
    d.put_scalar("window", static_cast<double>(frames * steps_per_frame) * dyn.dt, "sqrt(m/k_n)",
                 "length of the averaging window (frames x frame_dt)");
    d.put_scalar("drift_tolerance", tol, "d",
                 "largest intruder displacement over the window of a static seed");
    d.put_scalar_int("frames", frames, "1", "frames per seed");
    d.put_scalar_int("seeds", n_static, "1", "number of static packings averaged");
    d.put_scalar_int("seeds_requested", n_seeds, "1", "stress.seeds: packings run");
    d.set_attribute("kernel", ctx.string("stress.kernel"));
    d.set_attribute("kinetic", ctx.string("stress.kinetic"));
    d.set_attribute("intruder_bond", ctx.string("stress.intruder_bond"));
    {
      std::string r;
      for (const auto& q : stop_reasons) r += (r.empty() ? "" : ",") + q;
      d.set_attribute("drag_stop_reasons", r);
    }
    {
      std::vector<double> ids, drift, settle, speed;
      std::vector<std::int64_t> is_static, windows;
      for (const auto& q : status) {
        ids.push_back(static_cast<double>(q.pack_seed));
        drift.push_back(q.drift);
        settle.push_back(q.settle_time);
        speed.push_back(q.end_speed);
        is_static.push_back(q.is_static ? 1 : 0);
        windows.push_back(q.windows);
      }
      d.put("seed/pack_seed", ids, "1", "pack.seed of every seed run [seed requested]");
      d.put_int("seed/static", is_static, "1",
                "1: the seed held still over its averaging window and is averaged; 0: creeping, "
                "left out [seed requested]");
      d.put("seed/intruder_drift", drift, "d",
            "largest intruder displacement in x over the last averaging window [seed requested]");
      d.put("seed/settle_time", settle, "sqrt(m/k_n)",
            "settling after the drag run before that window [seed requested]");
      d.put_int("seed/windows", windows, "1", "averaging windows tried [seed requested]");
      d.put("seed/end_speed", speed, "d/sqrt(m/k_n)",
            "|V| of the upper intruder at the end [seed requested]");
    }

    // Grid.
    std::vector<double> gx(nx), gy(ny);
    for (int i = 0; i < grid.nx; ++i) gx[i] = grid.x(i);
    for (int j = 0; j < grid.ny; ++j) gy[j] = grid.y(j);
    // The grid group reads as a netCDF/xarray dataset: the fields carry the
    // dimensions (y, x) or (seed, y, x), and x, y, seed are its coordinates.
    d.put("field/x", gx, "d", "node x, relative to the intruder centres (x = 0)");
    d.put("field/y", gy, "d", "node y (intruder centres at -+Delta/2)");
    d.set_dims("field/x", {"x"});
    d.set_dims("field/y", {"y"});
    {
      std::vector<std::int64_t> static_seeds;
      for (const auto& q : status)
        if (q.is_static) static_seeds.push_back(q.pack_seed);
      d.put_int("field/seed", static_seeds, "1", "pack.seed of each static seed averaged");
      d.set_dims("field/seed", {"seed"});
    }

    // Mean and standard error over the static seeds of a per-seed quantity.
    auto stats = [&](auto get, std::size_t len, std::vector<double>& all, std::vector<double>& mean,
                     std::vector<double>& err) {
      all.assign(ns * len, 0.0);
      mean.assign(len, 0.0);
      err.assign(len, 0.0);
      for (std::size_t s = 0; s < ns; ++s)
        for (std::size_t k = 0; k < len; ++k) all[s * len + k] = get(seeds[s], k);
      for (std::size_t k = 0; k < len; ++k) {
        double m = 0.0;
        for (std::size_t s = 0; s < ns; ++s) m += all[s * len + k];
        m /= static_cast<double>(ns);
        double v = 0.0;
        for (std::size_t s = 0; s < ns; ++s) v += (all[s * len + k] - m) * (all[s * len + k] - m);
        mean[k] = m;
        err[k] =
            ns > 1 ? std::sqrt(v / static_cast<double>(ns - 1) / static_cast<double>(ns)) : 0.0;
      }
    };
    auto put_stats = [&](const std::string& name, auto get, std::size_t len,
                         std::vector<std::uint64_t> shape, const std::string& unit,
                         const std::string& what) {
      std::vector<double> all, mean, err;
      stats(get, len, all, mean, err);
      std::vector<std::uint64_t> seed_shape = {ns};
      seed_shape.insert(seed_shape.end(), shape.begin(), shape.end());
      d.put(name, mean, unit, what + ", mean over the static seeds", shape);
      d.put(name + "_err", err, unit, what + ", standard error over the static seeds", shape);
      d.put(name + "_seed", all, unit, what + ", per static seed [seed, ...]", seed_shape);
      if (name.rfind("field/", 0) == 0) {
        d.set_dims(name, {"y", "x"});
        d.set_dims(name + "_err", {"y", "x"});
        d.set_dims(name + "_seed", {"seed", "y", "x"});
      }
      return mean;
    };

    const std::size_t ng = grid.size();
    const std::vector<std::uint64_t> gshape = {ny, nx};
    const std::string fdesc = " on the grid [y, x] (compression positive, contact + kinetic)";
    auto sxx = put_stats(
        "field/sigma_xx",
        [](const SeedOutput& s, std::size_t k) {
          return s.grid.contact_xx[k] + s.grid.kinetic_xx[k];
        },
        ng, gshape, "k_n", "sigma_xx" + fdesc);
    auto sxy = put_stats(
        "field/sigma_xy",
        [](const SeedOutput& s, std::size_t k) {
          return s.grid.contact_xy[k] + s.grid.kinetic_xy[k];
        },
        ng, gshape, "k_n", "sigma_xy = sum r_x f_y ..." + fdesc);
    auto syx = put_stats(
        "field/sigma_yx",
        [](const SeedOutput& s, std::size_t k) {
          return s.grid.contact_yx[k] + s.grid.kinetic_xy[k];
        },
        ng, gshape, "k_n", "sigma_yx = sum r_y f_x ..." + fdesc);
    put_stats(
        "field/sigma_yy",
        [](const SeedOutput& s, std::size_t k) {
          return s.grid.contact_yy[k] + s.grid.kinetic_yy[k];
        },
        ng, gshape, "k_n", "sigma_yy" + fdesc);
    put_stats(
        "field/density", [](const SeedOutput& s, std::size_t k) { return s.grid.density[k]; }, ng,
        gshape, "m/d^2", "coarse-grained mass density on the grid [y, x]");

    // Surface stresses.
    const double R = 0.5 * D;
    const double frac_near = analysis::material_fraction(R + offsets[0], R, cp.w);
    const double frac_far = analysis::material_fraction(R + offsets[1], R, cp.w);
    d.put("surface/theta", theta, "1", "bipolar angle vartheta of each surface node");
    d.put("surface/ds", nodes.ds, "d", "arc element J(rho0, vartheta) 2 pi/K at each node");
    d.put_scalar_int("surface/refinement", refine, "1",
                     "the tractions are computed on K x this many nodes (arc elements <= w/3); the "
                     "K nodes are every refinement-th of them");
    d.put_scalar("surface/width", arc_w, "d",
                 "width w of the arc kernel exp(-s^2/w^2)/(sqrt(pi) w)");
    d.put_scalar("surface/offset", offsets[0], "d",
                 "distance from the surface of the ring where sigma_vartheta_vartheta is read");
    d.put_scalar("surface/offset_far", offsets[1], "d",
                 "the second ring, for the spread of that estimate");
    d.put_scalar("surface/material_fraction", frac_near, "1",
                 "fraction of the bulk kernel at the ring point that lies outside the intruder; "
                 "the ring's sigma_vartheta_vartheta is divided by it");
    d.put_scalar("surface/material_fraction_far", frac_far, "1", "the same at the second ring");
    for (int up = 1; up >= 0; --up) {
      const std::string p = up ? "surface/upper/" : "surface/lower/";
      std::vector<double> sx, sy;
      for (std::size_t k = 0; k < nk; ++k) {
        const CartesianPoint q = geo.surface_point(theta[k], up == 1);
        sx.push_back(q.x);
        sy.push_back(q.y);
      }
      d.put(p + "x", sx, "d", "surface node x");
      d.put(p + "y", sy, "d", "surface node y (physical position of this intruder's node)");
      // Per seed, in the upper frame (the lower intruder mirrored).
      std::vector<analysis::SurfaceStress> trs;                    // at the K nodes
      std::vector<std::array<analysis::FourierSeries, 2>> series;  // of rr, rt from the fine nodes
      std::vector<std::vector<double>> tt_near, tt_far, tt_raw, tx, ty;
      for (const auto& s : seeds) {
        const analysis::SurfaceStress on_fine = analysis::surface_stress(fine, s.traction[up]);
        series.push_back(
            {analysis::fourier_dft_uniform(on_fine.rr, analysis::kAiryOrder, fine.theta0()),
             analysis::fourier_dft_uniform(on_fine.rt, analysis::kAiryOrder, fine.theta0())});
        trs.push_back({analysis::coarse_samples(on_fine.rr, refine),
                       analysis::coarse_samples(on_fine.rt, refine)});
        tx.push_back(analysis::coarse_samples(s.traction[up].tx, refine));
        ty.push_back(analysis::coarse_samples(s.traction[up].ty, refine));
        std::vector<double> a(nk), b(nk), c(nk);
        for (std::size_t k = 0; k < nk; ++k) {
          const double rho = up ? geo.rho0() : -geo.rho0();
          const double t0 =
              analysis::Bipolar::to_bipolar_stress(s.rings.total(ring_at(up, 0, k)), rho, theta[k])
                  .tt;
          const double t1 =
              analysis::Bipolar::to_bipolar_stress(s.rings.total(ring_at(up, 1, k)), rho, theta[k])
                  .tt;
          c[k] = t0;
          a[k] = t0 / frac_near;
          b[k] = t1 / frac_far;
        }
        tt_near.push_back(a);
        tt_far.push_back(b);
        tt_raw.push_back(c);
      }
      auto idx = [&](const SeedOutput& s) { return static_cast<std::size_t>(&s - seeds.data()); };
      const std::string frame =
          up ? " (bipolar frame; e_rho into the intruder)"
             : " (mirrored onto the upper surface, y -> -y; bipolar frame of the upper surface)";
      put_stats(
          p + "rr", [&](const SeedOutput& s, std::size_t k) { return trs[idx(s)].rr[k]; }, nk,
          {nk64}, "k_n", "sigma_rho_rho = t . e_rho from the contact tractions" + frame);
      put_stats(
          p + "rt", [&](const SeedOutput& s, std::size_t k) { return trs[idx(s)].rt[k]; }, nk,
          {nk64}, "k_n", "sigma_rho_vartheta = t . e_vartheta from the contact tractions" + frame);
      const auto n9 = static_cast<std::size_t>(analysis::kAiryOrder + 1);
      for (int c = 0; c < 2; ++c)
        for (int sc = 0; sc < 2; ++sc) {
          const std::string n = std::string(c == 0 ? "rr" : "rt") + (sc == 0 ? "_c" : "_s");
          put_stats(
              p + "fourier/" + n,
              [&](const SeedOutput& s, std::size_t k) {
                const analysis::FourierSeries& f = series[idx(s)][static_cast<std::size_t>(c)];
                return sc == 0 ? f.c[static_cast<Eigen::Index>(k)]
                               : f.s[static_cast<Eigen::Index>(k)];
              },
              n9, {n9}, "k_n",
              std::string(sc == 0 ? "cosine" : "sine") + " coefficients n = 0..8 of sigma_" +
                  (c == 0 ? "rho_rho" : "rho_vartheta") +
                  " (convention c0/2 + sum), exact DFT of the " + "traction on the fine nodes" +
                  frame);
        }
      put_stats(
          p + "tt", [&](const SeedOutput& s, std::size_t k) { return tt_near[idx(s)][k]; }, nk,
          {nk64}, "k_n",
          "sigma_vartheta_vartheta of the bulk field on the ring, over its material fraction" +
              frame);
      put_stats(
          p + "tt_far", [&](const SeedOutput& s, std::size_t k) { return tt_far[idx(s)][k]; }, nk,
          {nk64}, "k_n", "the same on the ring at twice the offset" + frame);
      put_stats(
          p + "tt_ring", [&](const SeedOutput& s, std::size_t k) { return tt_raw[idx(s)][k]; }, nk,
          {nk64}, "k_n",
          "sigma_vartheta_vartheta of the bulk field on the ring, uncorrected" + frame);
      put_stats(
          p + "tx", [&](const SeedOutput& s, std::size_t k) { return tx[idx(s)][k]; }, nk, {nk64},
          "k_n", "traction on the intruder along x, force per length" + frame);
      put_stats(
          p + "ty", [&](const SeedOutput& s, std::size_t k) { return ty[idx(s)][k]; }, nk, {nk64},
          "k_n", "traction on the intruder along y, force per length" + frame);
      // Cartesian components of the surface stress (upper frame).
      for (int c = 0; c < 3; ++c) {
        const char* n = c == 0 ? "xx" : c == 1 ? "xy" : "yy";
        put_stats(
            p + n,
            [&](const SeedOutput& s, std::size_t k) {
              const std::size_t i = idx(s);
              const auto x = analysis::Bipolar::to_cartesian_stress(
                  {trs[i].rr[k], trs[i].rt[k], tt_near[i][k]}, geo.rho0(), theta[k]);
              return c == 0 ? x.xx : c == 1 ? x.xy : x.yy;
            },
            nk, {nk64}, "k_n",
            std::string("sigma_") + n + " on the surface from rr, rt, tt" + frame);
      }
    }

    // Direct contact forces on the intruders (index 0: lower, 1: upper) and
    // the integral of the surface tractions (equal by construction).
    auto fx = put_stats(
        "forces/fx", [](const SeedOutput& s, std::size_t k) { return s.direct[k].x; }, 2, {2},
        "k_n d", "sum of the contact forces on each intruder along x [lower, upper]");
    auto fy = put_stats(
        "forces/fy", [](const SeedOutput& s, std::size_t k) { return s.direct[k].y; }, 2, {2},
        "k_n d", "sum of the contact forces on each intruder along y [lower, upper]");
    put_stats(
        "forces/surface_fx",
        [](const SeedOutput& s, std::size_t k) { return s.traction_force[k].x; }, 2, {2}, "k_n d",
        "integral of the surface traction along x [lower, upper]");
    put_stats(
        "forces/surface_fy",
        [](const SeedOutput& s, std::size_t k) { return s.traction_force[k].y; }, 2, {2}, "k_n d",
        "integral of the surface traction along y [lower, upper]");
    auto lift = put_stats(
        "forces/lift",
        [](const SeedOutput& s, std::size_t k) { return k == 0 ? s.direct[0].y : -s.direct[1].y; },
        2, {2}, "k_n d",
        "lift, positive = attraction toward the other intruder [lower: +F_y, upper: -F_y]");
    auto share = put_stats(
        "forces/load_share",
        [](const SeedOutput& s, std::size_t k) {
          return s.direct[k].x / (s.direct[0].x + s.direct[1].x);
        },
        2, {2}, "1", "each intruder's share of the pair's x load [lower, upper]");

    // Rings: traction of the bulk field and the kernel share it predicts.
    {
      std::vector<double> ro(offsets.begin() + kFirstDiagnosticRing, offsets.end()), pred;
      const double source =
          to_contact_point ? R : 0.0;  // where the intruder's forces enter the field
      for (double o : ro) pred.push_back(analysis::kernel_mass_inside_circle(source, R + o, cp.w));
      const std::size_t nr = ro.size();
      d.put("rings/offset", ro, "d", "ring distance from the intruder surface");
      d.put("rings/kernel_fraction", pred, "1",
            "share of the kernel centred where the intruder's contact forces act (its surface, or "
            "its "
            "centre for intruder_bond = centre) inside each ring");
      for (int comp = 0; comp < 2; ++comp)
        put_stats(
            comp == 0 ? "rings/fx" : "rings/fy",
            [&](const SeedOutput& s, std::size_t q) {
              const int up = static_cast<int>(q / nr);
              const std::size_t r = kFirstDiagnosticRing + q % nr;
              std::vector<CartesianPoint> pts(nk);
              std::vector<analysis::CartesianStress> sig(nk);
              for (std::size_t k = 0; k < nk; ++k) {
                pts[k] = ring_pts[ring_at(up, r, k)];
                sig[k] = s.rings.total(ring_at(up, r, k));
              }
              const PlaneForce F = analysis::ring_traction_force(geo, theta, pts, sig, up == 1);
              return comp == 0 ? F.x : F.y;
            },
            2 * nr, {2, static_cast<std::uint64_t>(nr)}, "k_n d",
            std::string("-oint sigma . n ds of the bulk field on each ring along ") +
                (comp == 0 ? "x" : "y") + " [lower, upper][ring]");
    }

    // Eq. (6) check, per seed.
    std::vector<double> eq6(ns * 4), integ(ns * 4), interior(ns * 4), eq6c(ns * 4), integc(ns * 4);
    std::vector<double> rel(ns), relc(ns);
    const double cell = grid.hx * grid.hy;
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& g = seeds[s].grid;
      double I[4] = {0, 0, 0, 0}, Ic[4] = {0, 0, 0, 0};
      for (std::size_t k = 0; k < ng; ++k) {
        Ic[0] += g.contact_xx[k];
        Ic[1] += g.contact_xy[k];
        Ic[2] += g.contact_yx[k];
        Ic[3] += g.contact_yy[k];
        I[0] += g.kinetic_xx[k];
        I[1] += g.kinetic_xy[k];
        I[2] += g.kinetic_xy[k];
        I[3] += g.kinetic_yy[k];
      }
      double num = 0, den = 0, numc = 0, denc = 0;
      for (int q = 0; q < 4; ++q) {
        const std::size_t at = s * 4 + static_cast<std::size_t>(q);
        integc[at] = Ic[q] * cell / area;
        integ[at] = (I[q] + Ic[q]) * cell / area;
        interior[at] = seeds[s].interior[q] / area;
        eq6[at] = seeds[s].eq6[q] / area;
        eq6c[at] = seeds[s].eq6_contact[q] / area;
        num = std::max(num, std::fabs(integ[at] + interior[at] - eq6[at]));
        den = std::max(den, std::fabs(eq6[at]));
        numc = std::max(numc, std::fabs(integc[at] + interior[at] - eq6c[at]));
        denc = std::max(denc, std::fabs(eq6c[at]));
      }
      rel[s] = den > 0 ? num / den : 0.0;
      relc[s] = denc > 0 ? numc / denc : 0.0;
    }
    const std::vector<std::uint64_t> s4 = {ns, 4};
    const std::string comps = " [seed, (xx, xy, yx, yy)]";
    d.put("check/eq6_box_average", eq6, "k_n",
          "paper Eq. (6): (1/(Lx Ly)) sum (m v v + r_ij F_ij), frame average" + comps, s4);
    d.put("check/eq6_contact", eq6c, "k_n", "its contact part" + comps, s4);
    d.put("check/domain_integral", integ, "k_n",
          "integral of the coarse-grained stress over the grid, over Lx Ly" + comps, s4);
    d.put("check/domain_integral_contact", integc, "k_n", "its contact part" + comps, s4);
    d.put("check/intruder_interior", interior, "k_n",
          "sum (r_I - c) F over intruder contacts, over Lx Ly: the branch parts inside the "
          "intruders that contact-point segments leave out (0 for intruder_bond = centre)" +
              comps,
          s4);
    d.put("check/rel_error", rel, "1",
          "max |domain_integral + intruder_interior - eq6| / max |eq6| per seed");
    d.put("check/rel_error_contact", relc, "1", "the same for the contact parts alone");
    const double max_rel = *std::max_element(rel.begin(), rel.end());
    const double max_relc = *std::max_element(relc.begin(), relc.end());

    // Headline: the peak stresses in the scale of the paper, sigma* = sigma/(F/(pi d)).
    const double scale = F_drag / std::numbers::pi;
    double peak_xx = 0, peak_xy = 0;
    for (std::size_t k = 0; k < ng; ++k) {
      peak_xx = std::max(peak_xx, std::fabs(sxx[k]));
      peak_xy = std::max(peak_xy, std::fabs(0.5 * (sxy[k] + syx[k])));
    }
    double max_drift = 0.0;
    for (const auto& q : status)
      if (q.is_static) max_drift = std::max(max_drift, q.drift);
    result.summary = {{"seeds", n_static},
                      {"seeds_requested", n_seeds},
                      {"frames", frames},
                      {"F_drag", F_drag},
                      {"drag_stop_reasons", d.attribute("drag_stop_reasons")},
                      {"eq6_check_rel_error", max_rel},
                      {"eq6_check_rel_error_contact", max_relc},
                      {"fx_direct", fx},
                      {"fy_direct", fy},
                      {"lift_direct", lift},
                      {"load_share", share},
                      {"peak_sigma_xx_star", peak_xx / scale},
                      {"peak_sigma_xy_star", peak_xy / scale},
                      {"max_static_drift", max_drift}};
    return result;
  }
};

}  // namespace

const Stage& stress_stage() {
  static const StressStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
