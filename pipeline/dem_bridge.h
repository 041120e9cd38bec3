// Glue between configuration keys / artifacts and the DEM engine: which keys
// describe the scene and the dynamics, how a dem::State is laid out in an
// artifact (one self-describing dataset per array under a prefix), and the
// conversion of engine progress into task progress.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/coarse_grain.h"
#include "analysis/surface_traction.h"
#include "dem/dem.h"
#include "io/artifact_file.h"
#include "pipeline/stage.h"

namespace granudrag::pipeline {

// Keys read to build a dem::Scene (besides the size artifact).
const std::vector<std::string>& scene_keys();
// Keys read to build dem::DynamicsParams (contact law, bottom friction,
// intruder motion, time step).
const std::vector<std::string>& dynamics_keys();
// The contact law and its parameters (contact.law, k_n, k_t, eta_n, eta_t,
// mu): a subset of dynamics_keys(), for stages that need only the law.
const std::vector<std::string>& contact_keys();
// Concatenation helper for Stage::keys().
std::vector<std::string> join_keys(std::initializer_list<std::vector<std::string>> lists);

dem::Scene scene_from(const StageContext& ctx, const io::ArtifactData& size);
// The contact law and its parameters, from the keys of contact_keys().
dem::ContactParams contact_from(const StageContext& ctx);
// The dynamics of a stage's run, with F_drag on each intruder (k_n d; 0 for
// a bed at rest).
dem::DynamicsParams dynamics_from(const StageContext& ctx, const dem::Scene& scene,
                                  double drag_force);

// The same from a Config, for code outside a stage (the benchmarks reading a
// cached run): the box and disk counts as given; the time step as the
// stages choose it.
dem::Scene scene_of_config(const io::Config& c, double lx, double ly, std::int64_t n_small,
                           std::int64_t n_large);
dem::DynamicsParams dynamics_of_config(const io::Config& c, const dem::Scene& scene,
                                       double drag_force);
// The config an artifact was made with, from its manifest's "params" (every
// key its stage reads; the rest at their defaults).
io::Config config_of_manifest(const nlohmann::json& params, const io::Schema& schema);

// What the keys alone show wrong, before anything runs (Stage::preflight),
// each as "file:line: key = value: why":
//   preflight_size      Eq. (A.6) has no root for N, phi, ... (stage size);
//   preflight_scene     the intruders do not fit between the walls, phi above
//                       what the packer can reach (stage pack);
//   preflight_dynamics  the time step beyond its stability bound (stages
//                       that integrate).
std::vector<std::string> preflight_size(const io::Config& c);
std::vector<std::string> preflight_scene(const io::Config& c);
std::vector<std::string> preflight_dynamics(const io::Config& c);

void put_state(io::ArtifactData& out, const std::string& prefix, const dem::State& s);
dem::State get_state(const io::ArtifactData& in, const std::string& prefix);

// The contact forces on each intruder as surface contacts (analysis/
// surface_traction.h), index k = 0 .. n_intruders - 1 in id order (for two
// intruders: 0 the lower at -Delta/2, 1 the upper at +Delta/2). The point of
// a contact is where its bond segments end, r_j + (r_j - overlap/2) n with n
// the unit vector from disk j to the intruder, i.e. -(R - overlap/2) n from
// the intruder's centre; the force is the one on the intruder.
std::vector<std::vector<analysis::SurfaceContact>> intruder_surface_contacts(
    const dem::State& st, const std::vector<dem::ContactRecord>& contacts, int n_intruders);

// The contacts of one frame as the coarse-grainer takes them. With
// to_contact_point, a contact of disk j with an intruder is the segment from
// r_j to the contact point, r_j + (r_j - overlap/2) n (n from j to the
// intruder), listed from the disk with the force on the disk; every other
// contact (and every contact without it) is the whole branch r_i - r_j with
// the force on i. interior (xx, xy, yx, yy), when given, receives the sum
// of (r_I - c) f_I over the cut contacts: the parts of the branches inside
// the intruders, c taken from the intruder's side (intruder_surface_contacts),
// so that the coarse-grained field plus it equals the Eq. (6) branch sum
// only if both sides agree on where the contact is.
std::vector<analysis::Contact> coarse_grain_contacts(
    const dem::State& st, const std::vector<dem::ContactRecord>& contacts, bool to_contact_point,
    std::array<double, 4>* interior = nullptr);

// A dem::Progress that forwards to the task's progress line.
dem::Progress progress_of(const StageContext& ctx, const std::string& unit = "steps");

}  // namespace granudrag::pipeline
