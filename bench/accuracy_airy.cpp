// Study 4 of bench_accuracy (accuracy_studies.h): the Fourier order and the Airy reconstruction.
#include "accuracy_studies.h"

namespace granudrag::bench::accuracy {

namespace {

// ------------------------------------------------------------- 4. Airy fit

void study_airy_impl(const Options& o, const CacheReader& cache) {
  std::printf("== 4 Airy fit\n");
  const auto stress_path = find_stress_artifact(cache);
  if (!stress_path) {
    std::printf("  no stress artifact in %s: skipped\n", cache.root().c_str());
    return;
  }
  const auto st = CacheReader::load(*stress_path);
  if (!st) return;
  using namespace analysis;
  const double Delta = st->scalar("Delta"), D = st->scalar("D");
  const Bipolar geo(Delta, D);
  const std::vector<double>& theta = st->f64("surface/theta");
  const std::vector<double>* comp[3] = {&st->f64("surface/upper/rr"), &st->f64("surface/upper/rt"),
                                        &st->f64("surface/upper/tt")};
  const int repeats = o.quick ? 20 : 200;

  // (a) Order of the surface series: relative RMS residual at the ring samples.
  CsvTable ta({"order", "ring_rel_rms_residual", "wall_s_per_fit", "default"});
  PlotSeries sa;
  std::vector<double> nv, rv;
  for (int n = 4; n <= 12; ++n) {
    WallTimer timer;
    double num = 0, den = 0;
    for (int r = 0; r < repeats; ++r) {
      num = den = 0;
      for (const auto* v : comp) {
        const FourierSeries f = fourier_least_squares(theta, *v, n);
        for (std::size_t k = 0; k < theta.size(); ++k) {
          num += (f(theta[k]) - (*v)[k]) * (f(theta[k]) - (*v)[k]);
          den += (*v)[k] * (*v)[k];
        }
      }
    }
    const double wall = timer.seconds() / repeats;
    const double res = std::sqrt(num / den);
    ta.row(
        {std::to_string(n), CsvTable::num(res), CsvTable::num(wall), n == kAiryOrder ? "1" : "0"});
    std::printf("  (a) order %2d: ring residual %.4f, %.2e s per fit of the three components\n", n,
                res, wall);
    if (n == kAiryOrder) sa.default_index = static_cast<int>(sa.cost.size());
    sa.cost.push_back(wall);
    sa.error.push_back(res);
    nv.push_back(n);
    rv.push_back(res);
  }
  ta.write(o.out / "airy_series.csv");
  const double pa = observed_order(nv, rv);
  sa.label =
      "ring residual of the order-n series (n = 4 ... 12): order " + order_text(pa) + " in n";

  // (b) Airy reconstruction from the order-8 series truncated to n.
  WallTimer tc;
  const AiryFitMatrix C = airy_fit_matrix(geo);
  const double wall_C = tc.seconds();
  const auto& gx = st->f64("field/x");
  const auto& gy = st->f64("field/y");
  Grid2D grid;
  grid.nx = static_cast<int>(gx.size());
  grid.ny = static_cast<int>(gy.size());
  grid.x0 = gx.front();
  grid.y0 = gy.front();
  grid.hx = gx[1] - gx[0];
  grid.hy = gy[1] - gy[0];
  const auto& dxx = st->f64("field/sigma_xx");
  const auto& dxy = st->f64("field/sigma_xy");
  const auto& dyx = st->f64("field/sigma_yx");
  const auto& dyy = st->f64("field/sigma_yy");
  std::vector<double> sym_xy(dxy.size());
  for (std::size_t k = 0; k < dxy.size(); ++k) sym_xy[k] = 0.5 * (dxy[k] + dyx[k]);
  std::array<FourierSeries, 3> full;
  for (int c = 0; c < 3; ++c) full[c] = fourier_least_squares(theta, *comp[c], kAiryOrder);
  auto reconstruct = [&](int n, double& wall) {
    WallTimer timer;
    std::array<FourierSeries, 3> cut = full;
    for (auto& f : cut)
      for (int m = n + 1; m <= kAiryOrder; ++m) f.c[m] = f.s[m] = 0.0;
    const AiryFitResult fit = airy_fit_solve(C, airy_surface_vector(cut[0], cut[1], cut[2]));
    CartesianStressField field = airy_reconstruct(fit.X, geo, grid);
    wall = timer.seconds();
    return field;
  };
  double wall8 = 0;
  const CartesianStressField f8 = reconstruct(kAiryOrder, wall8);
  std::vector<int> mask = region_mask(grid, Delta, D);
  for (std::size_t k = 0; k < mask.size(); ++k) mask[k] = mask[k] && std::isfinite(f8.xx[k]);
  CsvTable tb(
      {"input_order", "rel_l2_vs_dem", "rel_l2_vs_order8", "wall_s", "wall_s_matrix_C", "default"});
  PlotSeries sb;
  std::vector<double> n2, e2;
  for (int n = 4; n <= 12; ++n) {
    double wall = 0;
    const CartesianStressField f = reconstruct(std::min(n, kAiryOrder), wall);
    for (int r = 1; r < 5; ++r) {  // wall time: best of five identical solves
      double again = 0;
      reconstruct(std::min(n, kAiryOrder), again);
      wall = std::min(wall, again);
    }
    const double e_dem = relative_l2({&f.xx, &f.xy, &f.yy}, {&dxx, &sym_xy, &dyy}, mask);
    const double e_8 = relative_l2({&f.xx, &f.xy, &f.yy}, {&f8.xx, &f8.xy, &f8.yy}, mask);
    tb.row({std::to_string(n), CsvTable::num(e_dem), CsvTable::num(e_8), CsvTable::num(wall),
            CsvTable::num(wall_C), n == kAiryOrder ? "1" : "0"});
    std::printf(
        "  (b) input order %2d%s: L2 error vs DEM %.4f, vs order 8 %.3g, %.3f s (+ %.3f s for C)\n",
        n, n > kAiryOrder ? " (= 8: the fit uses n <= 8 only)" : "", e_dem, e_8, wall, wall_C);
    if (n == kAiryOrder) sb.default_index = static_cast<int>(sb.cost.size());
    if (n <= kAiryOrder) {
      sb.cost.push_back(wall + wall_C);
      sb.error.push_back(e_dem);
      if (n < kAiryOrder) {
        n2.push_back(n);
        e2.push_back(e_8);
      }
    }
  }
  tb.write(o.out / "airy_truncation.csv");
  sb.label = "Airy field L2 error vs DEM, input truncated to n = 4 ... 8";
  PlotSeries sc;  // the same runs: the truncation error itself
  for (std::size_t i = 0; i < n2.size(); ++i) {
    sc.cost.push_back(sb.cost[i]);
    sc.error.push_back(e2[i]);
  }
  const double pc = observed_order(n2, e2);
  sc.label =
      "Airy field truncated to n = 4 ... 7 vs the n = 8 field: order " + order_text(pc) + " in n";
  std::printf("  (b) truncation error vs n: order %s\n", order_text(pc).c_str());
  bench::plot_error_against_cost(
      o.out / "airy.png", "Airy fit: surface Fourier order n (default 8; the fit uses n <= 8)",
      "wall time (s)", "relative error", {sa, sb, sc});
}

}  // namespace

void study_airy(const Options& o, const CacheReader& cache) {
  study_airy_impl(o, cache);
}

}  // namespace granudrag::bench::accuracy
