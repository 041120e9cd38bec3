// Studies 5 and 1d of bench_accuracy (accuracy_studies.h): the yield search and F_Y against dt.
#include "accuracy_studies.h"

namespace granudrag::bench::accuracy {

namespace {

// ----------------------------------------------------------- 5. yield search

// The steady keys of a yield search's probes, in probe order (the artifact's
// comma-separated `probe_keys` attribute).
std::vector<std::string> probe_keys(const io::ArtifactData& yield) {
  std::vector<std::string> keys;
  std::string cur;
  for (char c : yield.attribute("probe_keys") + ",") {
    if (c == ',') {
      if (!cur.empty()) keys.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return keys;
}

void study_yield_impl(const Options& o, const CacheReader& cache) {
  std::printf("== 5 yield search\n");
  CsvTable t({"search", "mu_b", "probe", "force", "moved", "F_lo", "F_hi", "relative_width",
              "probe_wall_s", "cumulative_wall_s", "relative_width_target", "final"});
  std::vector<PlotSeries> series;
  std::set<std::string> plotted;  // (mu_b, probe forces) of the searches drawn
  int searches = 0;
  for (const auto& path : cache.artifacts("yield")) {
    const auto y = CacheReader::load(path);
    if (!y || !y->has_attribute("probe_keys")) continue;
    const auto m = CacheReader::json_attribute(path, "granudrag_manifest");
    const auto& params = m["params"];
    const double mu_b = params.value("bottom.mu_b", std::nan(""));
    const double target = params.value("yield.relative_width", std::nan(""));
    const double max_time = params.value("drag.max_time", std::nan(""));
    const std::string label = "\\mu_b = " + fmt(mu_b, 2) + ", max\\_time " + fmt(max_time, 5);
    const std::vector<std::string> keys = probe_keys(*y);
    const auto& force = y->f64("probe_force");
    const auto& moves = y->i64("probe_moves");
    if (keys.size() != force.size()) continue;
    std::set<std::string> seen;
    double cum = 0, f_lo = -INFINITY, f_hi = INFINITY;
    PlotSeries s;
    std::vector<double> widths;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const double w = cache.chain_wall_seconds("steady", keys[k], seen);
      cum += w;
      if (moves[k])
        f_hi = std::min(f_hi, force[k]);
      else
        f_lo = std::max(f_lo, force[k]);
      const double rel = std::isfinite(f_lo) && std::isfinite(f_hi)
                             ? (f_hi - f_lo) / (0.5 * (f_hi + f_lo))
                             : std::nan("");
      t.row({path.stem().string().substr(0, 12), CsvTable::num(mu_b), std::to_string(k + 1),
             CsvTable::num(force[k]), moves[k] ? "1" : "0",
             CsvTable::num(std::isfinite(f_lo) ? f_lo : std::nan("")),
             CsvTable::num(std::isfinite(f_hi) ? f_hi : std::nan("")), CsvTable::num(rel),
             CsvTable::num(w), CsvTable::num(cum), CsvTable::num(target),
             k + 1 == keys.size() ? "1" : "0"});
      s.cost.push_back(cum);
      s.error.push_back(rel);
      if (std::isfinite(rel)) widths.push_back(rel);
    }
    s.default_index = static_cast<int>(s.cost.size()) - 1;
    // Halving rate: geometric mean of width ratios between bracketed probes.
    const double per_probe =
        widths.size() >= 2 ? std::pow(widths.back() / widths.front(), 1.0 / (widths.size() - 1))
                           : std::nan("");
    std::printf("  %s (%s): %zu probes, final width %s (target %s), %.0f s; width x %s per probe\n",
                path.stem().string().substr(0, 12).c_str(), label.c_str(), keys.size(),
                fmt(widths.empty() ? std::nan("") : widths.back()).c_str(), fmt(target).c_str(),
                cum, fmt(per_probe).c_str());
    s.label = label + ": width x" + fmt(per_probe, 2) + " per probe";
    ++searches;
    // The figure shows the paper profile's searches (target width 0.05,
    // drag.max_time 8000 t0), each distinct search once.
    std::string id = fmt(mu_b, 6);
    for (double f : force) id += "," + fmt(f, 17);
    if (target == 0.05 && max_time == 8000.0 && plotted.insert(id).second) series.push_back(s);
  }
  if (searches == 0) {
    std::printf("  no yield artifact in %s: skipped\n", cache.root().c_str());
    return;
  }
  t.write(o.out / "yield.csv");
  bench::plot_error_against_cost(
      o.out / "yield.png", "Yield search: relative bracket width after each probe (marked: final)",
      "cumulative probe wall time (s)", "(F_{hi} - F_{lo}) / F_Y", series);
}

// ------------------------------------------------ 1d. F_Y against the time step

// The yield searches of configs/convergence-yield.yaml (cache passed with
// --yield-cache): one per time step. The time step of a search is the `dt` of
// the drag run behind its first probe. Error: |F_Y(dt) - F_Y(ref)| / F_Y(ref)
// with ref the smallest dt, plotted against the wall time of the search and
// everything upstream of it; each search's own bracket (F_hi - F_lo) / F_Y is
// the resolution, written beside it.
void study_yield_timestep_impl(const Options& o) {
  std::printf("== 1d F_Y against the time step\n");
  if (o.yield_cache.empty()) {
    std::printf("  run configs/convergence-yield.yaml and pass its cache with --yield-cache\n");
    return;
  }
  const CacheReader cache(o.yield_cache);
  struct Row {
    double dt, f_lo, f_hi, f_y, wall;
  };
  std::vector<Row> rows;
  for (const auto& path : cache.artifacts("yield")) {
    const auto y = CacheReader::load(path);
    if (!y || !y->has_attribute("probe_keys")) continue;
    const auto m = CacheReader::json_attribute(path, "granudrag_manifest");
    if (m["params"].value("yield.relative_width", 0.0) != 0.02) continue;
    const std::vector<std::string> keys = probe_keys(*y);
    if (keys.empty()) continue;
    const std::string& first = keys.front();
    // steady -> drag: the drag run of the first probe holds dt.
    const auto sm =
        CacheReader::json_attribute(cache.artifact("steady", first), "granudrag_manifest");
    if (!sm.is_object() || !sm.contains("upstream") || !sm["upstream"].contains("drag")) continue;
    const auto drag =
        CacheReader::load(cache.artifact("drag", sm["upstream"]["drag"].get<std::string>()));
    if (!drag) continue;
    std::set<std::string> seen;
    double wall = cache.chain_wall_seconds("yield", path.stem().string(), seen);
    for (const std::string& k : keys) wall += cache.chain_wall_seconds("steady", k, seen);
    rows.push_back(
        {drag->scalar("dt"), y->scalar("F_lo"), y->scalar("F_hi"), y->scalar("F_Y"), wall});
  }
  if (rows.size() < 2) {
    std::printf("  fewer than two searches with yield.relative_width 0.02 in %s: skipped\n",
                cache.root().c_str());
    return;
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
    return a.dt != b.dt ? a.dt > b.dt : a.wall < b.wall;
  });
  // With rotating disks the automatic step is capped at t_c/37.7 (the
  // tangential dashpot bound, docs/stability.md), so the coarser requests run
  // at that step: the same search, kept once (the cheaper run).
  rows.erase(std::unique(rows.begin(), rows.end(),
                         [](const Row& a, const Row& b) { return a.dt == b.dt; }),
             rows.end());
  const Row& ref = rows.back();
  const double tc = 3.14159265358979323846;  // t_c of the small-small pair, t0
  // Each F_Y is known to its bracket only, so the error plotted is the bound
  // |F_Y(dt) - F_Y(ref)| <= |midpoint difference| + both half-brackets.
  CsvTable t({"tc_over_dt", "dt_t0", "F_lo", "F_hi", "F_Y", "relative_bracket",
              "midpoint_difference_vs_finest", "error_bound_vs_finest", "wall_s"});
  PlotSeries s;
  s.label = "F_Y (\\mu_b = 0.2, \\Delta = 15d): bound on the error against the finest dt";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    const double diff = std::fabs(r.f_y - ref.f_y) / ref.f_y;
    const double bound =
        (std::fabs(r.f_y - ref.f_y) + 0.5 * (r.f_hi - r.f_lo) + 0.5 * (ref.f_hi - ref.f_lo)) /
        ref.f_y;
    const double bracket = (r.f_hi - r.f_lo) / r.f_y;
    t.row({CsvTable::num(tc / r.dt), CsvTable::num(r.dt), CsvTable::num(r.f_lo),
           CsvTable::num(r.f_hi), CsvTable::num(r.f_y), CsvTable::num(bracket), CsvTable::num(diff),
           CsvTable::num(bound), CsvTable::num(r.wall)});
    std::printf(
        "  dt = t_c/%.1f: F_Y in (%.5f, %.5f], midpoint %.5f, bracket %.1f%%, midpoint difference "
        "to t_c/%.0f %.2f%%, error bound %.2f%%, %.0f s\n",
        tc / r.dt, r.f_lo, r.f_hi, r.f_y, 100 * bracket, tc / ref.dt, 100 * diff, 100 * bound,
        r.wall);
    if (i + 1 < rows.size()) {
      s.cost.push_back(r.wall);
      s.error.push_back(bound);
      if (std::fabs(tc / r.dt - 50.0) < 0.5) s.default_index = static_cast<int>(s.cost.size()) - 1;
    }
  }
  t.write(o.out / "yield_timestep.csv");
  bench::plot_error_against_cost(o.out / "yield_timestep.png",
                                 "F_Y against the time step (t_c/37.7 ... t_c/400; marked: t_c/50)",
                                 "wall time of the search (s)",
                                 "bound on |F_Y - F_Y(finest dt)| / F_Y", {s});
}

}  // namespace

void study_yield(const Options& o, const CacheReader& cache) {
  study_yield_impl(o, cache);
}

void study_yield_timestep(const Options& o) {
  study_yield_timestep_impl(o);
}

}  // namespace granudrag::bench::accuracy
