#include "pipeline/dem_bridge.h"

#include <cmath>
#include <stdexcept>

#include "model/system_size.h"

namespace granudrag::pipeline {

const std::vector<std::string>& scene_keys() {
  static const std::vector<std::string> keys = {
      "scene.size_ratio", "scene.D", "scene.intruder_density", "scene.N_intruder", "scene.Delta"};
  return keys;
}

const std::vector<std::string>& dynamics_keys() {
  static const std::vector<std::string> keys = {"contact.law",
                                                "contact.k_n",
                                                "contact.k_t",
                                                "contact.eta_n",
                                                "contact.eta_t",
                                                "contact.mu",
                                                "contact.rotation",
                                                "bottom.mu_b",
                                                "bottom.g",
                                                "bottom.law",
                                                "intruder.motion",
                                                "integration.dt",
                                                "integration.tc_fraction"};
  return keys;
}

const std::vector<std::string>& contact_keys() {
  static const std::vector<std::string> keys = {"contact.law",   "contact.k_n",   "contact.k_t",
                                                "contact.eta_n", "contact.eta_t", "contact.mu"};
  return keys;
}

std::vector<std::string> join_keys(std::initializer_list<std::vector<std::string>> lists) {
  std::vector<std::string> out;
  for (const auto& l : lists) out.insert(out.end(), l.begin(), l.end());
  return out;
}

namespace {

// The scene and dynamics from any source of keys (a task's StageContext, or
// a Config before anything runs): both have real(), integer(), string() and
// boolean().
template <class Keys>
dem::Scene scene_of(const Keys& k, double lx, double ly, std::int64_t n_small,
                    std::int64_t n_large) {
  dem::Scene s;
  s.lx = lx;
  s.ly = ly;
  s.n_small = n_small;
  s.n_large = n_large;
  s.small_diameter = 1.0;
  s.large_diameter = k.real("scene.size_ratio");
  s.small_mass = 1.0;
  s.walls = true;
  s.n_intruders = static_cast<int>(k.integer("scene.N_intruder"));
  s.intruder_diameter = k.real("scene.D");
  s.intruder_spacing = k.real("scene.Delta");
  s.intruder_density = k.real("scene.intruder_density");
  return s;
}

template <class Keys>
dem::ContactParams contact_of(const Keys& k) {
  dem::ContactParams c;
  c.law = dem::contact_law_named(k.string("contact.law"));
  c.kn = k.real("contact.k_n");
  c.kt = k.real("contact.k_t");
  c.eta_n = k.real("contact.eta_n");
  c.eta_t = k.real("contact.eta_t");
  c.mu = k.real("contact.mu");
  return c;
}

template <class Keys>
dem::DynamicsParams dynamics_of(const Keys& k, const dem::Scene& scene) {
  dem::DynamicsParams p;
  p.contact = contact_of(k);
  p.rotation = k.boolean("contact.rotation");
  p.mu_bottom = k.real("bottom.mu_b");
  p.gravity = k.real("bottom.g");
  p.bottom_friction = k.string("bottom.law") == "sign" ? dem::BottomFriction::NaiveSign
                                                       : dem::BottomFriction::Implicit;
  p.intruder_motion = k.string("intruder.motion") == "independent"
                          ? dem::IntruderMotion::Independent
                          : dem::IntruderMotion::RigidGroup;
  double dt = k.real("integration.dt");
  if (dt == 0.0) dt = dem::automatic_time_step(scene, p, k.real("integration.tc_fraction"));
  p.dt = dt;
  return p;
}

model::SystemSizeInput size_input(const io::Config& c) {
  model::SystemSizeInput in;
  in.N = c.integer("scene.N");
  in.phi = c.real("scene.phi");
  in.aspect_ratio = c.real("scene.aspect_ratio");
  in.size_ratio = c.real("scene.size_ratio");
  in.D = c.real("scene.D");
  in.N_intruder = c.integer("scene.N_intruder");
  return in;
}

std::string strip_prefix(std::string what) {
  for (const char* p : {"dem: scene ", "dem: "})
    if (what.rfind(p, 0) == 0) return what.substr(std::string(p).size());
  return what;
}

std::string value_of(const io::Config& c, const std::string& key) {
  return key + " = " + io::canonical_text(c.value(key));
}

}  // namespace

dem::Scene scene_from(const StageContext& ctx, const io::ArtifactData& size) {
  return scene_of(ctx, size.scalar("Lx"), size.scalar("Ly"), size.scalar_int("n_small"),
                  size.scalar_int("n_large"));
}

dem::ContactParams contact_from(const StageContext& ctx) {
  return contact_of(ctx);
}

dem::DynamicsParams dynamics_from(const StageContext& ctx, const dem::Scene& scene,
                                  double drag_force) {
  dem::DynamicsParams p = dynamics_of(ctx, scene);
  p.drag_force = drag_force;
  p.threads = ctx.threads();
  dem::check_time_step(p.dt, scene, p);  // refuses an unstable dt with the bound it breaks
  return p;
}

dem::Scene scene_of_config(const io::Config& c, double lx, double ly, std::int64_t n_small,
                           std::int64_t n_large) {
  return scene_of(c, lx, ly, n_small, n_large);
}

dem::DynamicsParams dynamics_of_config(const io::Config& c, const dem::Scene& scene,
                                       double drag_force) {
  dem::DynamicsParams p = dynamics_of(c, scene);
  p.drag_force = drag_force;
  dem::check_time_step(p.dt, scene, p);
  return p;
}

io::Config config_of_manifest(const nlohmann::json& params, const io::Schema& schema) {
  std::map<std::string, io::Value> values;
  for (auto it = params.begin(); it != params.end(); ++it) {
    const io::ParamSpec* spec = schema.find(it.key());
    if (!spec) continue;  // a key of another version of the schema
    const nlohmann::json& v = it.value();
    switch (spec->type) {
      case io::ValueType::Bool:
        values[it.key()] = v.get<bool>();
        break;
      case io::ValueType::Int:
        values[it.key()] = v.get<std::int64_t>();
        break;
      case io::ValueType::Real:
        values[it.key()] = v.get<double>();
        break;
      case io::ValueType::String:
        values[it.key()] = v.get<std::string>();
        break;
      case io::ValueType::RealList:
        values[it.key()] = v.get<std::vector<double>>();
        break;
    }
  }
  return io::Config(schema).with(values, "manifest");
}

std::vector<std::string> preflight_size(const io::Config& c) {
  try {
    model::solve_system_size(size_input(c));
  } catch (const model::SystemSizeError& e) {
    return {c.where("scene.N") + value_of(c, "scene.N") + " with " + value_of(c, "scene.phi") +
            ": the system size of App. A cannot be solved: " + e.what()};
  }
  return {};
}

// The packer (FIRE compression of the bidisperse mix, 1:1 in number, size
// ratio 1.4) reaches phi = 0.84 and stops jammed at 0.85, as random close
// packing of this mix (phi_J ~ 0.842, O'Hern et al. 2003) says it must.
constexpr double kJammingPhi = 0.845;

std::vector<std::string> preflight_scene(const io::Config& c) {
  model::SystemSize size;
  try {
    size = model::solve_system_size(size_input(c));
  } catch (const model::SystemSizeError&) {
    return {};  // the size stage's preflight says why
  }
  std::vector<std::string> problems;
  try {
    dem::validate_scene(scene_of(c, size.Lx, size.Ly, size.n_small, size.n_large));
  } catch (const std::invalid_argument& e) {
    const bool spacing = std::string(e.what()).find("intruder") != std::string::npos;
    const std::string key = spacing ? "scene.Delta" : "scene.N";
    problems.push_back(c.where(key) + value_of(c, key) + " (box " + io::canonical_text(size.Lx) +
                       " d x " + io::canonical_text(size.Ly) + " d): " + strip_prefix(e.what()));
  }
  const double ratio = c.real("scene.size_ratio");
  if (ratio >= 1.2 && ratio <= 2.0 && c.real("scene.phi") > kJammingPhi)
    problems.push_back(c.where("scene.phi") + value_of(c, "scene.phi") +
                       " is above what this bidisperse mix packs to: random close packing is "
                       "phi_J ~ 0.842, and the packer stops jammed above 0.845; allowed phi <= "
                       "0.845");
  return problems;
}

std::vector<std::string> preflight_dynamics(const io::Config& c) {
  model::SystemSize size;
  try {
    size = model::solve_system_size(size_input(c));
  } catch (const model::SystemSizeError&) {
    return {};
  }
  const dem::Scene scene = scene_of(c, size.Lx, size.Ly, size.n_small, size.n_large);
  try {
    const dem::DynamicsParams p = dynamics_of(c, scene);
    dem::check_time_step(p.dt, scene, p);
  } catch (const std::invalid_argument& e) {
    const std::string key =
        c.real("integration.dt") > 0 ? "integration.dt" : "integration.tc_fraction";
    return {c.where(key) + value_of(c, key) + ": " + strip_prefix(e.what())};
  }
  return {};
}

void put_state(io::ArtifactData& out, const std::string& prefix, const dem::State& s) {
  const std::string p = prefix + "/";
  auto ints32 = [](const std::vector<std::int32_t>& v) {
    return std::vector<std::int64_t>(v.begin(), v.end());
  };
  out.put_scalar(p + "lx", s.lx, "d", "box width (periodic in x)");
  out.put_scalar(p + "ly", s.ly, "d", "distance between the wall lines");
  out.put_scalar(p + "time", s.time, "sqrt(m/k_n)", "simulated time");
  out.put_scalar_int(p + "step", s.step, "1", "steps taken");
  out.put_scalar_int(p + "forces_valid", s.forces_valid ? 1 : 0, "1",
                     "1 if fx, fy belong to the stored positions and velocities");
  out.put(p + "x", s.x, "d", "particle x, wrapped into [-lx/2, lx/2)");
  out.put(p + "y", s.y, "d", "particle y");
  out.put(p + "vx", s.vx, "d/sqrt(m/k_n)", "velocity x");
  out.put(p + "vy", s.vy, "d/sqrt(m/k_n)", "velocity y");
  out.put(p + "fx", s.fx, "k_n d", "contact force x at `time`");
  out.put(p + "fy", s.fy, "k_n d", "contact force y at `time`");
  out.put(p + "omega", s.omega, "1/sqrt(m/k_n)", "angular velocity (empty without rotation)");
  out.put(p + "torque", s.torque, "k_n d^2", "contact torque (empty without rotation)");
  out.put(p + "radius", s.radius, "d", "radius");
  out.put(p + "mass", s.mass, "m", "mass");
  out.put_int(p + "species", ints32(s.species), "1", "0 small, 1 large, 2 intruder");
  out.put_int(p + "kind", ints32(s.kind), "1", "0 mobile, 1 wall, 2 intruder");
  out.put_int(p + "intruder_image", s.intruder_image, "1",
              "periodic image of each intruder: unwrapped x = x + image lx");
  std::vector<std::int64_t> si, sj;
  std::vector<double> sxi;
  for (const auto& t : s.springs) {
    si.push_back(t.i);
    sj.push_back(t.j);
    sxi.push_back(t.xi);
  }
  out.put_int(p + "spring_i", si, "1", "tangential spring: first particle id");
  out.put_int(p + "spring_j", sj, "1", "tangential spring: second particle id");
  out.put(p + "spring_xi", sxi, "d", "tangential spring elongation");
}

dem::State get_state(const io::ArtifactData& in, const std::string& prefix) {
  const std::string p = prefix + "/";
  auto ints32 = [](const std::vector<std::int64_t>& v) {
    return std::vector<std::int32_t>(v.begin(), v.end());
  };
  dem::State s;
  s.lx = in.scalar(p + "lx");
  s.ly = in.scalar(p + "ly");
  s.time = in.scalar(p + "time");
  s.step = in.scalar_int(p + "step");
  s.forces_valid = in.scalar_int(p + "forces_valid") != 0;
  s.x = in.f64(p + "x");
  s.y = in.f64(p + "y");
  s.vx = in.f64(p + "vx");
  s.vy = in.f64(p + "vy");
  s.fx = in.f64(p + "fx");
  s.fy = in.f64(p + "fy");
  s.omega = in.f64(p + "omega");
  s.torque = in.f64(p + "torque");
  s.radius = in.f64(p + "radius");
  s.mass = in.f64(p + "mass");
  s.species = ints32(in.i64(p + "species"));
  s.kind = ints32(in.i64(p + "kind"));
  s.intruder_image = in.i64(p + "intruder_image");
  const auto& si = in.i64(p + "spring_i");
  const auto& sj = in.i64(p + "spring_j");
  const auto& sxi = in.f64(p + "spring_xi");
  if (si.size() != sj.size() || si.size() != sxi.size())
    throw std::runtime_error("artifact state: spring arrays differ in length");
  for (std::size_t k = 0; k < si.size(); ++k) s.springs.push_back({si[k], sj[k], sxi[k]});
  return s;
}

std::vector<std::vector<analysis::SurfaceContact>> intruder_surface_contacts(
    const dem::State& st, const std::vector<dem::ContactRecord>& contacts, int n_intruders) {
  const std::size_t n = st.size();
  if (n_intruders < 0 || static_cast<std::size_t>(n_intruders) > n)
    throw std::invalid_argument("intruder_surface_contacts: more intruders than particles");
  const std::size_t first = n - static_cast<std::size_t>(n_intruders);
  std::vector<std::vector<analysis::SurfaceContact>> out(static_cast<std::size_t>(n_intruders));
  for (const dem::ContactRecord& c : contacts) {
    const auto i = static_cast<std::size_t>(c.i);
    if (i < first || st.kind[i] != static_cast<std::int32_t>(dem::Kind::Intruder)) continue;
    const double L = std::hypot(c.branch_x, c.branch_y);
    const double nx = c.branch_x / L, ny = c.branch_y / L;  // from disk j to the intruder
    const double arm = st.radius[i] - 0.5 * c.overlap;      // intruder centre to contact point
    out[i - first].push_back({-arm * nx, -arm * ny, c.fx, c.fy});
  }
  return out;
}

std::vector<analysis::Contact> coarse_grain_contacts(
    const dem::State& st, const std::vector<dem::ContactRecord>& contacts, bool to_contact_point,
    std::array<double, 4>* interior) {
  std::vector<analysis::Contact> cg;
  cg.reserve(contacts.size());
  const auto intruder = static_cast<std::int32_t>(dem::Kind::Intruder);
  for (const dem::ContactRecord& c : contacts) {
    const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    if (to_contact_point && st.kind[i] == intruder) {
      const double L = std::hypot(c.branch_x, c.branch_y);
      const double nx = c.branch_x / L, ny = c.branch_y / L;  // from disk j to intruder i
      const double lj = st.radius[j] - 0.5 * c.overlap;       // disk centre to contact point
      cg.push_back({j, i, -lj * nx, -lj * ny, -c.fx, -c.fy});
      if (interior) {
        const double arm = st.radius[i] - 0.5 * c.overlap;  // contact point to intruder centre
        (*interior)[0] += arm * nx * c.fx;
        (*interior)[1] += arm * nx * c.fy;
        (*interior)[2] += arm * ny * c.fx;
        (*interior)[3] += arm * ny * c.fy;
      }
    } else {
      cg.push_back({i, j, c.branch_x, c.branch_y, c.fx, c.fy});
    }
  }
  return cg;
}

dem::Progress progress_of(const StageContext& ctx, const std::string& unit) {
  TaskProgress* tp = &ctx.progress();
  return [tp, unit](std::int64_t done, std::int64_t total) {
    tp->update(static_cast<double>(done), static_cast<double>(total), unit);
  };
}

}  // namespace granudrag::pipeline
