// Stage `fit`: the Airy-function fit of paper Sec. 3.2 and the two-term
// Airy function of Sec. 4, from the surface stresses of the `stress` stage.
//
// 1. For each intruder (the upper one, the lower one mirrored onto the upper
//    surface) the seed-averaged surface stresses sigma_rho_rho,
//    sigma_rho_vartheta (contact tractions) and sigma_vartheta_vartheta
//    (bulk field over its material fraction) are reduced to Fourier series
//    up to n = fit.order (= 8) by the exact DFT of the uniform nodes;
//    Sigma_surf (35 entries, paper order) from them. Their mean is the
//    symmetric estimate ("mean"), which the reconstructed field uses.
// 2. C (35 x 35) from the exact Airy basis stresses on rho = rho0
//    (analysis::airy_fit_matrix), solved by SVD of the column-equilibrated C
//    (analysis::airy_fit_solve). A geometry whose scaled C has numerical rank
//    below 35 (threshold fit.rank_tol) or a scaled condition number above
//    fit.max_cond is refused with an error naming both. X is also solved
//    seed by seed, for its seed-to-seed error.
// 3. Force balances, asserted on every artifact (the stage fails otherwise):
//    the integral of the fed series, oint (sigma_rr e_rho + sigma_rt
//    e_vartheta) ds, equals the summed contact force on that intruder within
//    1% of its magnitude; the Airy field's own net force (analysis::
//    airy_net_force), F_x = 2 pi tanh(rho0/2) (E + G) = 2 pi sqrt((Delta -
//    D)/(Delta + D)) (E + G) and F_y = -2 pi F, equals it within 2%.
// 4. Normalisations: E and B1 over F_drag/(pi d) (the paper's unit) and over
//    the intruder's own x load L/(pi d), L = -F_x (the force it exerts on
//    the bed), beside the force-consistent E = F_x/(2 pi tanh(rho0/2)), i.e.
//    -1/(2 tanh(rho0/2)) in units of L/(pi d) (-0.866 at Delta = 20 d).
//    B1 rests on sigma_vartheta_vartheta's mean (the 35th equation); its
//    spread is the B1 of the same fit with the ring at twice the offset.
// 5. Surface round trip: the Airy stress of X on rho = rho0, projected on
//    the same Fourier modes, against Sigma_surf (relative 2-norm).
// 6. sigma_xx, sigma_xy, sigma_yy of X and of the two-term function
//    (E = -F/(pi d), B1 = F/(pi d)) on the stress grid, and the amplitude
//    lambda of each (model x lambda ~ simulation, least squares, per seed)
//    in front of (x > 0) and behind (x < 0) the pair, over the square
//    |x|, |y| <= fit.region_half_size without a band fit.surface_band at the
//    surfaces. lambda > 1: the model underestimates the simulation.
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "analysis/airy_fit.h"
#include "analysis/airy_fourier.h"
#include "analysis/airy_stress.h"
#include "analysis/bipolar.h"
#include "analysis/surface_traction.h"
#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

using namespace granudrag::analysis;

std::vector<double> to_vec(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

struct MeanErr {
  double mean = 0.0, err = 0.0;
};

MeanErr mean_err(const std::vector<double>& v) {
  MeanErr r;
  const auto n = static_cast<double>(v.size());
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= n;
  if (v.size() > 1) {
    double s = 0.0;
    for (double x : v) s += (x - r.mean) * (x - r.mean);
    r.err = std::sqrt(s / (n - 1.0) / n);
  }
  return r;
}

class FitStage final : public Stage {
 public:
  bool runs_on_submitter() const override { return true; }
  std::string name() const override { return "fit"; }
  int version() const override { return 3; }
  std::string description() const override {
    return "Airy fit C X = Sigma_surf of both intruders' surface stresses (contact tractions), "
           "with "
           "their force balances, reconstructed and two-term fields and their front/rear "
           "amplitudes";
  }
  std::vector<std::string> upstream() const override { return {"stress"}; }
  std::vector<std::string> keys() const override {
    return {"fit.order", "fit.rank_tol", "fit.max_cond", "fit.region_half_size",
            "fit.surface_band"};
  }

  StageResult run(const StageContext& ctx) const override {
    const io::ArtifactData& st = ctx.input("stress");
    const int order = static_cast<int>(ctx.integer("fit.order"));
    if (order != kAiryOrder)
      throw std::invalid_argument("fit: only fit.order = " + std::to_string(kAiryOrder) +
                                  " is supported");
    const double Delta = st.scalar("Delta"), D = st.scalar("D"), F_drag = st.scalar("F_drag");
    const Bipolar geo(Delta, D);
    const std::vector<double>& theta = st.f64("surface/theta");
    const std::size_t K = theta.size();
    const SurfaceNodes nodes = surface_nodes(geo, static_cast<int>(K));
    for (std::size_t k = 0; k < K; ++k)
      if (std::fabs(nodes.theta[k] - theta[k]) > 1e-12)
        throw std::invalid_argument(
            "fit: the stress artifact's surface angles are not the uniform nodes");
    const auto n_seeds = static_cast<std::size_t>(st.scalar_int("seeds"));
    const double tanh_half = std::tanh(0.5 * geo.rho0());
    const double pi = std::numbers::pi;

    const AiryFitMatrix C = airy_fit_matrix(geo);
    AiryFitOptions opt;
    opt.rank_tol = ctx.real("fit.rank_tol");
    const double max_cond = ctx.real("fit.max_cond");

    // Surface stresses [intruder 0 lower (mirrored), 1 upper], seed mean and per seed.
    auto comp = [&](int k, const std::string& c) -> const std::vector<double>& {
      return st.f64(std::string(k ? "surface/upper/" : "surface/lower/") + c);
    };
    const auto& fx_dir = st.f64("forces/fx");
    const auto& fy_dir = st.f64("forces/fy");
    const auto& fx_dir_seed = st.f64("forces/fx_seed");
    const auto& fy_dir_seed = st.f64("forces/fy_seed");

    StageResult out;
    io::ArtifactData& d = out.data;
    const auto n35 = static_cast<std::uint64_t>(kAiryUnknowns);
    const double unit = F_drag / pi;  // F_drag/(pi d)
    const double E_consistent_per_load = -1.0 / (2.0 * tanh_half);

    // 1-3 per intruder and for their mean.
    struct Fitted {
      SurfaceAiryFit mean, far;
      std::vector<SurfaceAiryFit> seeds;
      PlaneForce direct, surface;     // physical frame for an intruder; upper frame for the mean
      std::vector<double> load_seed;  // -F_x per seed
    };
    std::array<Fitted, 3> fits;  // 0 lower, 1 upper, 2 mean
    // The series fed to the fit: sigma_rr and sigma_rt as stored (exact DFT
    // of the tractions on the stress stage's fine nodes), sigma_tt the DFT
    // of its K node values; k = 2 averages the two intruders; seed < 0: the
    // seed mean.
    const auto n9 = static_cast<std::size_t>(kAiryOrder + 1);
    auto stored_series = [&](int k, const std::string& c, long seed) {
      FourierSeries f;
      f.c = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n9));
      f.s = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n9));
      for (int i : {0, 1}) {
        if (k < 2 && i != k) continue;
        const double wgt = k < 2 ? 1.0 : 0.5;
        const std::string base = "fourier/" + c;
        const auto& cc = comp(i, base + "_c" + (seed < 0 ? "" : "_seed"));
        const auto& ss = comp(i, base + "_s" + (seed < 0 ? "" : "_seed"));
        const std::size_t off = seed < 0 ? 0 : static_cast<std::size_t>(seed) * n9;
        for (std::size_t q = 0; q < n9; ++q) {
          f.c[static_cast<Eigen::Index>(q)] += wgt * cc[off + q];
          f.s[static_cast<Eigen::Index>(q)] += wgt * ss[off + q];
        }
      }
      return f;
    };
    auto node_series = [&](int k, const std::string& c, long seed) {
      std::vector<double> v(K, 0.0);
      for (int i : {0, 1}) {
        if (k < 2 && i != k) continue;
        const double wgt = k < 2 ? 1.0 : 0.5;
        const auto& a = comp(i, c + (seed < 0 ? "" : "_seed"));
        const std::size_t off = seed < 0 ? 0 : static_cast<std::size_t>(seed) * K;
        for (std::size_t q = 0; q < K; ++q) v[q] += wgt * a[off + q];
      }
      return fourier_dft_uniform(v, kAiryOrder, nodes.theta0());
    };
    std::vector<std::vector<double>> mean_rr(3), mean_rt(3), mean_tt(3);
    for (int k = 0; k < 2; ++k) {
      mean_rr[k] = comp(k, "rr");
      mean_rt[k] = comp(k, "rt");
      mean_tt[k] = comp(k, "tt");
    }
    for (int k = 0; k < 3; ++k) {
      Fitted& F = fits[k];
      F.mean = airy_fit_series(C, stored_series(k, "rr", -1), stored_series(k, "rt", -1),
                               node_series(k, "tt", -1), opt);
      F.far = airy_fit_series(C, F.mean.rr, F.mean.rt, node_series(k, "tt_far", -1), opt);
      if (F.mean.fit.rank < kAiryUnknowns || !(F.mean.fit.cond_scaled <= max_cond)) {
        std::ostringstream m;
        m << "fit: C X = Sigma_surf is numerically singular for Delta = " << Delta
          << " d, D = " << D << " d: rank " << F.mean.fit.rank << " of " << kAiryUnknowns
          << " (fit.rank_tol = " << opt.rank_tol
          << "), cond2 of the column-scaled C = " << F.mean.fit.cond_scaled
          << " (fit.max_cond = " << max_cond << "), cond2(C) = " << F.mean.fit.cond
          << "; refusing to fit";
        throw std::runtime_error(m.str());
      }
      // Seed by seed.
      for (std::size_t s = 0; s < n_seeds; ++s) {
        const long sl = static_cast<long>(s);
        F.seeds.push_back(airy_fit_series(C, stored_series(k, "rr", sl), stored_series(k, "rt", sl),
                                          node_series(k, "tt", sl), opt));
        const double lo = -fx_dir_seed[s * 2], up = -fx_dir_seed[s * 2 + 1];
        F.load_seed.push_back(k == 0 ? lo : k == 1 ? up : 0.5 * (lo + up));
      }
      // Forces: the direct sum, and the integral of the fed series.
      PlaneForce S = fourier_surface_force(nodes, F.mean.rr, F.mean.rt);
      if (k == 0) {
        F.direct = {fx_dir[0], fy_dir[0]};
        S.y = -S.y;  // back from the mirror
      } else if (k == 1) {
        F.direct = {fx_dir[1], fy_dir[1]};
      } else {
        F.direct = {0.5 * (fx_dir[0] + fx_dir[1]), 0.5 * (-fy_dir[0] + fy_dir[1])};  // upper frame
      }
      F.surface = S;
      const double mag = std::hypot(F.direct.x, F.direct.y);
      const double err = std::hypot(F.surface.x - F.direct.x, F.surface.y - F.direct.y);
      if (!(err <= 0.01 * mag)) {
        std::ostringstream m;
        m << "fit: the surface stresses fed to the fit of "
          << (k == 0   ? "the lower"
              : k == 1 ? "the upper"
                       : "the mean")
          << " intruder integrate to (" << F.surface.x << ", " << F.surface.y
          << ") k_n d, more than 1% from its "
          << "contact force (" << F.direct.x << ", " << F.direct.y << ")";
        throw std::runtime_error(m.str());
      }
      const PlaneForce airy = airy_net_force(geo, F.mean.fit.X);
      const PlaneForce airy_phys = {airy.x, k == 0 ? -airy.y : airy.y};
      if (!(std::hypot(airy_phys.x - F.direct.x, airy_phys.y - F.direct.y) <= 0.02 * mag)) {
        std::ostringstream m;
        m << "fit: the Airy field of fit " << k << " (0 lower, 1 upper, 2 mean) carries "
          << "(2 pi tanh(rho0/2) (E + G), -2 pi F) = (" << airy_phys.x << ", " << airy_phys.y
          << ") k_n d, more than 2% from the intruder's contact force (" << F.direct.x << ", "
          << F.direct.y << ")";
        throw std::runtime_error(m.str());
      }
    }

    // Output per fit.
    const char* group[3] = {"lower/", "upper/", "mean/"};
    for (int k = 0; k < 3; ++k) {
      const Fitted& F = fits[k];
      const std::string g = group[k];
      const AiryCoefficients& X = F.mean.fit.X;
      std::vector<double> X_seed(n_seeds * kAiryUnknowns);
      for (std::size_t s = 0; s < n_seeds; ++s)
        for (int i = 0; i < kAiryUnknowns; ++i) X_seed[s * kAiryUnknowns + i] = F.seeds[s].fit.X[i];
      std::vector<double> X_err(kAiryUnknowns, 0.0);
      for (int i = 0; i < kAiryUnknowns; ++i) {
        std::vector<double> v;
        for (std::size_t s = 0; s < n_seeds; ++s) v.push_back(X_seed[s * kAiryUnknowns + i]);
        X_err[i] = mean_err(v).err;
      }
      const std::string who = k == 0   ? " (lower intruder, mirrored onto the upper surface)"
                              : k == 1 ? " (upper intruder)"
                                       : " (mean of the upper and the mirrored lower intruder)";
      d.put(g + "Sigma_surf", to_vec(F.mean.Sigma), "k_n",
            "rr C(0..8), rr S(1..8), rt C(0..8), rt S(1..8), rr C(0) + tt C(0)" + who);
      d.put(g + "X", to_vec(X), "k_n d",
            "x1 = E, x2 = F, x3 = G, x4 = D0, A1..A8, A'1..A'8, B1..B8, B'2..B'8" + who);
      d.put(g + "X_err", X_err, "k_n d", "standard error of X over the seeds" + who);
      d.put(g + "X_seed", X_seed, "k_n d", "X fitted seed by seed [seed, unknown]" + who,
            {static_cast<std::uint64_t>(n_seeds), n35});
      d.put(g + "X_far", to_vec(F.far.fit.X), "k_n d",
            "X with sigma_vartheta_vartheta from the ring at twice the offset" + who);
      for (int c = 0; c < 3; ++c) {
        const char* n = c == 0 ? "rr" : c == 1 ? "rt" : "tt";
        const FourierSeries& fs = c == 0 ? F.mean.rr : c == 1 ? F.mean.rt : F.mean.tt;
        d.put(g + "fourier/" + n + "_c", to_vec(fs.c), "k_n",
              std::string("cosine coefficients of sigma_") + n + who);
        d.put(g + "fourier/" + n + "_s", to_vec(fs.s), "k_n",
              std::string("sine coefficients of sigma_") + n + who);
      }
      const std::string frame = k == 2 ? " (upper frame: the lower's y force mirrored)" : "";
      d.put(g + "force/direct", {F.direct.x, F.direct.y}, "k_n d",
            "summed contact force on the intruder (x, y), frame and seed mean" + frame);
      d.put(g + "force/surface", {F.surface.x, F.surface.y}, "k_n d",
            "oint (sigma_rr e_rho + sigma_rt e_vartheta) ds of the series fed to the fit (x, y)" +
                frame);
      const PlaneForce airy = airy_net_force(geo, X);
      d.put(g + "force/airy", {airy.x, k == 0 ? -airy.y : airy.y}, "k_n d",
            "net force of the fitted Airy field on the surface, (2 pi tanh(rho0/2) (E + G), "
            "-2 pi F) (x, y)" +
                frame);
      const MeanErr load = mean_err(F.load_seed);
      d.put_scalar(g + "load", -F.direct.x, "k_n d",
                   "x load L = -F_x the intruder exerts on the bed");
      d.put_scalar(g + "load_err", load.err, "k_n d", "its standard error over the seeds");
      // E and B1 in both units, with errors over the seeds.
      std::vector<double> E_F, B1_F, E_L, B1_L;
      for (std::size_t s = 0; s < n_seeds; ++s) {
        const AiryCoefficients& Xs = F.seeds[s].fit.X;
        E_F.push_back(Xs[airy_index::E] / unit);
        B1_F.push_back(Xs[airy_index::B(1)] / unit);
        E_L.push_back(Xs[airy_index::E] / (F.load_seed[s] / pi));
        B1_L.push_back(Xs[airy_index::B(1)] / (F.load_seed[s] / pi));
      }
      const double L = -F.direct.x;
      const double eF = X[airy_index::E] / unit, bF = X[airy_index::B(1)] / unit;
      const double eL = X[airy_index::E] / (L / pi), bL = X[airy_index::B(1)] / (L / pi);
      const double b_far = F.far.fit.X[airy_index::B(1)] / unit;
      d.put(g + "E_over_F_pi", {eF, mean_err(E_F).err}, "1",
            "E/(F_drag/(pi d)) and its standard error over the seeds");
      d.put(g + "B1_over_F_pi", {bF, mean_err(B1_F).err}, "1",
            "B1/(F_drag/(pi d)) and its standard error");
      d.put(g + "E_over_load_pi", {eL, mean_err(E_L).err}, "1",
            "E/(L/(pi d)), L the own x load, and its error");
      d.put(g + "B1_over_load_pi", {bL, mean_err(B1_L).err}, "1", "B1/(L/(pi d)) and its error");
      d.put_scalar(
          g + "B1_over_F_pi_far", b_far, "1",
          "B1/(F_drag/(pi d)) with sigma_vartheta_vartheta from the ring at twice the offset");
      d.put_scalar(g + "E_consistent_over_F_pi", E_consistent_per_load * L / F_drag, "1",
                   "force-consistent E = F_x/(2 pi tanh(rho0/2)) over F_drag/(pi d)");
    }
    d.put_scalar("E_consistent_over_load_pi", E_consistent_per_load, "1",
                 "force-consistent E over L/(pi d): -1/(2 tanh(rho0/2)) = -pi/(2 pi sqrt((Delta - "
                 "D)/(Delta + D)))");

    // The symmetric fit drives the rest.
    const Fitted& M = fits[2];
    const AiryFitResult& fit = M.mean.fit;
    const AiryCoefficients& X = fit.X;

    // How well the order-8 series reproduce the node values (paper Fig. 5), upper intruder.
    auto series_rms = [&](const FourierSeries& f, const std::vector<double>& v) {
      double num = 0, den = 0;
      for (std::size_t k = 0; k < K; ++k) {
        num += (f(theta[k]) - v[k]) * (f(theta[k]) - v[k]);
        den += v[k] * v[k];
      }
      return den > 0 ? std::sqrt(num / den) : 0.0;
    };
    const std::array<const FourierSeries*, 3> U = {&fits[1].mean.rr, &fits[1].mean.rt,
                                                   &fits[1].mean.tt};
    const double rms[3] = {series_rms(*U[0], mean_rr[1]), series_rms(*U[1], mean_rt[1]),
                           series_rms(*U[2], mean_tt[1])};

    // Surface round trip.
    const double a = geo.a(), rho0 = geo.rho0();
    auto component = [&](int which) {
      return fourier_project(
          [&](double t) {
            const BipolarStress s = airy_stress_bipolar(X, a, rho0, t);
            return which == 0 ? s.rr : which == 1 ? s.rt : s.tt;
          },
          order);
    };
    const AirySurfaceVector Sigma_back =
        airy_surface_vector(component(0), component(1), component(2));
    const double roundtrip = (Sigma_back - M.mean.Sigma).norm() / M.mean.Sigma.norm();

    // Fields and amplitudes.
    const auto& gx = st.f64("field/x");
    const auto& gy = st.f64("field/y");
    Grid2D grid;
    grid.nx = static_cast<int>(gx.size());
    grid.ny = static_cast<int>(gy.size());
    grid.x0 = gx.front();
    grid.y0 = gy.front();
    grid.hx = grid.nx > 1 ? gx[1] - gx[0] : 1.0;
    grid.hy = grid.ny > 1 ? gy[1] - gy[0] : 1.0;
    const CartesianStressField full = airy_reconstruct(X, geo, grid);
    const AiryCoefficients X2 = simple_airy(F_drag);
    const CartesianStressField simple = airy_reconstruct(X2, geo, grid);
    const std::size_t ng = grid.size();
    const double half = ctx.real("fit.region_half_size");
    const double band = ctx.real("fit.surface_band");
    std::vector<int> region = comparison_region(grid, geo, half, band, RegionSide::Both);
    for (std::size_t k = 0; k < ng; ++k)
      if (!std::isfinite(full.xx[k]) || !std::isfinite(simple.xx[k])) region[k] = 0;
    std::array<std::vector<int>, 2> side = {
        comparison_region(grid, geo, half, band, RegionSide::Front),
        comparison_region(grid, geo, half, band, RegionSide::Rear)};
    for (auto& m : side)
      for (std::size_t k = 0; k < ng; ++k) m[k] = m[k] && region[k];
    if (std::count(side[0].begin(), side[0].end(), 1) == 0 ||
        std::count(side[1].begin(), side[1].end(), 1) == 0)
      throw std::invalid_argument(
          "fit: the comparison region holds no grid node in front of or behind the pair");
    // lambda[model][side][component], mean and error over the seeds.
    const auto& sxx_s = st.f64("field/sigma_xx_seed");
    const auto& sxy_s = st.f64("field/sigma_xy_seed");
    const auto& syx_s = st.f64("field/sigma_yx_seed");
    const auto& syy_s = st.f64("field/sigma_yy_seed");
    std::vector<double> lam(2 * 2 * 3), lam_err(2 * 2 * 3), lam_seed(n_seeds * 12);
    for (int mdl = 0; mdl < 2; ++mdl) {
      const CartesianStressField& f = mdl == 0 ? full : simple;
      for (int sd = 0; sd < 2; ++sd)
        for (int c = 0; c < 3; ++c) {
          const std::vector<double>& model = c == 0 ? f.xx : c == 1 ? f.xy : f.yy;
          std::vector<double> v;
          for (std::size_t s = 0; s < n_seeds; ++s) {
            std::vector<double> sim(ng);
            for (std::size_t k = 0; k < ng; ++k) {
              const std::size_t at = s * ng + k;
              sim[k] = c == 0 ? sxx_s[at] : c == 1 ? 0.5 * (sxy_s[at] + syx_s[at]) : syy_s[at];
            }
            v.push_back(model_amplitude(model, sim, side[sd]));
            lam_seed[s * 12 + static_cast<std::size_t>((mdl * 2 + sd) * 3 + c)] = v.back();
          }
          const MeanErr me = mean_err(v);
          lam[static_cast<std::size_t>((mdl * 2 + sd) * 3 + c)] = me.mean;
          lam_err[static_cast<std::size_t>((mdl * 2 + sd) * 3 + c)] = me.err;
        }
    }

    // Spectrum: E, B1 and the largest of the rest.
    const double absE = std::fabs(X[airy_index::E]), absB1 = std::fabs(X[airy_index::B(1)]);
    int next = -1;
    for (int i = 0; i < kAiryUnknowns; ++i) {
      if (i == airy_index::E || i == airy_index::B(1)) continue;
      if (next < 0 || std::fabs(X[i]) > std::fabs(X[next])) next = i;
    }
    const double absNext = std::fabs(X[next]);
    const bool dominant = std::min(absE, absB1) > absNext;

    // Lift: direct and from the fed series (attraction positive).
    std::vector<double> lift_direct = {fits[0].direct.y, -fits[1].direct.y};
    std::vector<double> lift_surface = {fits[0].surface.y, -fits[1].surface.y};
    std::vector<double> lift_dir_seed(n_seeds * 2);
    for (std::size_t s = 0; s < n_seeds; ++s) {
      lift_dir_seed[s * 2] = fy_dir_seed[s * 2];
      lift_dir_seed[s * 2 + 1] = -fy_dir_seed[s * 2 + 1];
    }

    const auto nx = static_cast<std::uint64_t>(grid.nx), ny = static_cast<std::uint64_t>(grid.ny);
    std::vector<double> Cv(kAiryUnknowns * kAiryUnknowns);
    for (int i = 0; i < kAiryUnknowns; ++i)
      for (int j = 0; j < kAiryUnknowns; ++j) Cv[i * kAiryUnknowns + j] = C(i, j);
    d.put("C", Cv, "1/d", "fit matrix of C X = Sigma_surf, row-major [equation, unknown]",
          {n35, n35});
    d.put("Sigma_surf", to_vec(M.mean.Sigma), "k_n", "mean/Sigma_surf: the symmetric estimate");
    d.put("Sigma_back", to_vec(Sigma_back), "k_n",
          "the same Fourier coefficients of the Airy stress of X on rho = rho0");
    d.put("X", to_vec(X), "k_n d",
          "mean/X: x1 = E, x2 = F, x3 = G, x4 = D0, A1..A8, A'1..A'8, B1..B8, B'2..B'8");
    d.put("X_err", d.f64("mean/X_err"), "k_n d", "standard error of X over the seeds");
    d.put("X_two_term", to_vec(X2), "k_n d",
          "the two-term function of Sec. 4: E = -F/pi, B1 = F/pi");
    d.put("singular_values", to_vec(fit.singular_values), "1/d", "of C, descending");
    d.put("singular_values_scaled", to_vec(fit.singular_values_scaled), "1",
          "of the column-scaled C");
    d.put_scalar("cond", fit.cond, "1", "2-norm condition number of C");
    d.put_scalar("cond_scaled", fit.cond_scaled, "1",
                 "2-norm condition number of the column-scaled C");
    d.put_scalar_int("rank", fit.rank, "1", "numerical rank of the column-scaled C");
    d.put_scalar("residual", fit.residual, "1", "|C X - Sigma_surf| / |Sigma_surf|");
    d.put_scalar("roundtrip_rel_error", roundtrip, "1", "|Sigma_back - Sigma_surf| / |Sigma_surf|");
    for (int c = 0; c < 3; ++c) {
      const char* n = c == 0 ? "rr" : c == 1 ? "rt" : "tt";
      d.put(std::string("fourier/") + n + "_c", to_vec(U[c]->c), "k_n",
            std::string("upper/fourier: cosine coefficients of sigma_") + n +
                " of the upper intruder");
      d.put(
          std::string("fourier/") + n + "_s", to_vec(U[c]->s), "k_n",
          std::string("upper/fourier: sine coefficients of sigma_") + n + " of the upper intruder");
    }
    d.put("fourier/series_rel_rms", {rms[0], rms[1], rms[2]}, "1",
          "rms of (order-8 series - node values) over rms of the node values, rr, rt, tt, upper "
          "intruder");
    const std::vector<std::uint64_t> gs = {ny, nx};
    // Each grid group (airy/, two_term/) reads as a netCDF/xarray dataset
    // with its own x, y coordinates (those of the stress artifact's field/).
    for (const char* g : {"airy/", "two_term/"}) {
      d.put(std::string(g) + "x", gx, "d", "node x (as in the stress artifact)");
      d.put(std::string(g) + "y", gy, "d", "node y");
      d.set_dims(std::string(g) + "x", {"x"});
      d.set_dims(std::string(g) + "y", {"y"});
    }
    d.put("airy/sigma_xx", full.xx, "k_n", "sigma_xx of X [y, x] (NaN inside the intruders)", gs);
    d.put("airy/sigma_xy", full.xy, "k_n", "sigma_xy of X [y, x]", gs);
    d.put("airy/sigma_yy", full.yy, "k_n", "sigma_yy of X [y, x]", gs);
    d.put("two_term/sigma_xx", simple.xx, "k_n", "sigma_xx of the two-term function [y, x]", gs);
    d.put("two_term/sigma_xy", simple.xy, "k_n", "sigma_xy of the two-term function [y, x]", gs);
    d.put("two_term/sigma_yy", simple.yy, "k_n", "sigma_yy of the two-term function [y, x]", gs);
    for (const char* f : {"airy/sigma_xx", "airy/sigma_xy", "airy/sigma_yy", "two_term/sigma_xx",
                          "two_term/sigma_xy", "two_term/sigma_yy"})
      d.set_dims(f, {"y", "x"});
    std::vector<std::int64_t> region_code(ng, 0);
    for (std::size_t k = 0; k < ng; ++k) region_code[k] = side[0][k] ? 1 : side[1][k] ? 2 : 0;
    d.put_int("region", region_code, "1",
              "comparison region [y, x]: 1 in front (x > 0), 2 behind (x < 0), 0 out", gs);
    const std::string lam_what =
        "model x lambda ~ simulation, least squares over the region, [model (fitted X, "
        "two-term)][side "
        "(front, rear)][component (xx, xy, yy)]";
    d.put("lambda/value", lam, "1", "amplitude lambda, mean over the seeds: " + lam_what,
          {2, 2, 3});
    d.put("lambda/err", lam_err, "1", "its standard error over the seeds", {2, 2, 3});
    d.put("lambda/seed", lam_seed, "1", "lambda per seed [seed][model][side][component]",
          {static_cast<std::uint64_t>(n_seeds), 2, 2, 3});
    d.put("lift/direct", lift_direct, "k_n d",
          "lift from the direct contact-force sum (attraction positive) [lower, upper]");
    d.put("lift/surface", lift_surface, "k_n d",
          "lift from the integral of the fed surface series [lower, upper]");
    d.put("lift/direct_seed", lift_dir_seed, "k_n d", "direct lift per seed [seed, intruder]",
          {static_cast<std::uint64_t>(n_seeds), 2});
    d.put_scalar("region_half_size", half, "d", "half side of the comparison region");
    d.put_scalar("surface_band", band, "d", "band around the intruder surfaces left out of it");

    auto pair_of = [&](const std::string& n) { return d.f64(n); };
    out.summary = {{"E", X[airy_index::E]},
                   {"B1", X[airy_index::B(1)]},
                   {"E_over_F_pi", pair_of("mean/E_over_F_pi")},
                   {"B1_over_F_pi", pair_of("mean/B1_over_F_pi")},
                   {"E_over_load_pi", pair_of("mean/E_over_load_pi")},
                   {"E_consistent_over_load_pi", E_consistent_per_load},
                   {"upper_E_over_F_pi", pair_of("upper/E_over_F_pi")},
                   {"lower_E_over_F_pi", pair_of("lower/E_over_F_pi")},
                   {"next_largest", airy_index::name(next)},
                   {"next_largest_abs", absNext},
                   {"E_B1_dominant", dominant},
                   {"cond", fit.cond},
                   {"cond_scaled", fit.cond_scaled},
                   {"residual", fit.residual},
                   {"roundtrip_rel_error", roundtrip},
                   {"series_rel_rms", {rms[0], rms[1], rms[2]}},
                   {"lambda_fit_front_xx_xy_yy", {lam[0], lam[1], lam[2]}},
                   {"lambda_fit_rear_xx_xy_yy", {lam[3], lam[4], lam[5]}},
                   {"lambda_two_term_front_xx_xy_yy", {lam[6], lam[7], lam[8]}},
                   {"lambda_two_term_rear_xx_xy_yy", {lam[9], lam[10], lam[11]}},
                   {"lift_direct", lift_direct},
                   {"lift_surface", lift_surface}};
    return out;
  }
};

}  // namespace

const Stage& fit_stage() {
  static const FitStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
