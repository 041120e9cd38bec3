// Study 2 of bench_accuracy (accuracy_studies.h): run length.
#include "accuracy_studies.h"

namespace granudrag::bench::accuracy {

namespace {

// ----------------------------------------------------------- 2. run length

void study_runlength_impl(const Options& o, const CacheReader& cache) {
  std::printf("== 2 run length\n");
  struct Run {
    fs::path path;
    std::string task;
    double duration = 0.0;
    double v_final = 0.0;  // V_running of the drag summary, d/t0
  };
  std::vector<Run> runs;
  for (const auto& path : cache.artifacts("drag")) {
    const auto summary = CacheReader::json_attribute(path, "granudrag_summary");
    if (!summary.is_object() || !summary.contains("duration")) continue;
    const std::string stop = summary.value("stop_reason", "");
    const double duration = summary["duration"].get<double>();
    if (stop == "stuck" || duration < 7999.0) continue;
    const double v_final = summary.value("V_running", 0.0);
    const auto attrs = CacheReader::attributes(path);
    const std::string task = attrs.count("granudrag_task") ? attrs.at("granudrag_task") : "?";
    bool duplicate = false;  // the same run stored under two stage versions
    for (const Run& r : runs)
      duplicate = duplicate || (r.task == task && std::fabs(r.duration - duration) < 1.0);
    if (!duplicate) runs.push_back({path, task, duration, v_final});
  }
  // The runs of at least 16000 t0 when there are three or more, else those of
  // at least 8000 t0; the fastest (the most clearly flowing) first.
  const auto long_runs =
      std::count_if(runs.begin(), runs.end(), [](const Run& r) { return r.duration >= 15999.0; });
  if (long_runs >= 3)
    runs.erase(
        std::remove_if(runs.begin(), runs.end(), [](const Run& r) { return r.duration < 15999.0; }),
        runs.end());
  if (runs.empty()) {
    std::printf("  no moving drag run of >= 8000 t0 in %s: skipped\n", cache.root().c_str());
    return;
  }
  std::stable_sort(runs.begin(), runs.end(),
                   [](const Run& a, const Run& b) { return a.v_final > b.v_final; });
  if (o.quick && runs.size() > 2) runs.resize(2);
  CsvTable table({"task", "prefix_t0", "V", "V_error", "rel_error", "transient_t0", "reliable",
                  "wall_s", "particle_steps", "abs_diff_from_longest", "full_run_cut_t0",
                  "V_error_with_full_run_cut"});
  std::vector<PlotSeries> series;
  for (const Run& r : runs) {
    const auto data = CacheReader::load(r.path);
    if (!data) continue;
    const std::string key = r.path.stem().string();
    const double wall = cache.wall_seconds("drag", key);
    const double sample_dt = data->scalar("sample_dt");
    const double dt = data->scalar("dt");
    const auto& shape = data->dataset("intruder_x").shape;
    const std::size_t n = shape.at(0), k = shape.at(1);
    const auto& xs = data->f64("intruder_x");
    const double particles = data->has("final_state/x")
                                 ? static_cast<double>(data->f64("final_state/x").size())
                                 : 4002.0;
    std::vector<double> lead(n);
    for (std::size_t i = 0; i < n; ++i) lead[i] = xs[i * k];
    // Prefixes up to the run's length (a run stopped at max_time ends a few
    // samples short of it: its whole series stands for the last prefix).
    const double length = static_cast<double>(n - 1) * sample_dt;
    std::vector<double> prefixes;
    for (double T : {1000.0, 2000.0, 4000.0, 8000.0, 16000.0, 32000.0})
      if (T <= 1.01 * length) prefixes.push_back(std::min(T, length));
    struct Point {
      double T, V, se, transient, wall, psteps;
      bool reliable;
      double se_fixed_cut;  // se of the mean over [cut, T] with the full run's cut, d/t0
    };
    std::vector<Point> pts;
    // The transient cut of the whole run, held fixed: the error of the mean
    // over [cut, T] separates the statistics from the transient detection.
    const std::vector<double> v_all = analysis::velocity_from_positions(lead, sample_dt);
    const std::size_t cut = analysis::estimate_steady(v_all).truncation.start;
    for (double T : prefixes) {
      const auto m = static_cast<std::size_t>(std::llround(T / sample_dt)) + 1;
      std::vector<double> head(lead.begin(),
                               lead.begin() + static_cast<std::ptrdiff_t>(std::min(m, n)));
      const std::vector<double> v = analysis::velocity_from_positions(head, sample_dt);
      const analysis::SteadyEstimate est = analysis::estimate_steady(v);
      const double frac = T / ((n - 1) * sample_dt);
      double se_fixed = std::nan("");
      if (v.size() > cut + 100)
        se_fixed =
            analysis::estimate_mean(std::span<const double>(v.data() + cut, v.data() + v.size()))
                .std_error;
      pts.push_back({T, est.mean.mean, est.mean.std_error,
                     static_cast<double>(est.truncation.start) * sample_dt, wall * frac,
                     particles * T / dt, est.mean.reliable, se_fixed});
    }
    PlotSeries s;
    std::vector<double> Ts, ses, production, se_fixed;
    const double cut_t = static_cast<double>(cut) * sample_dt;
    for (const Point& p : pts) {
      table.row({r.task, CsvTable::num(p.T), CsvTable::num(p.V), CsvTable::num(p.se),
                 CsvTable::num(p.se / p.V), CsvTable::num(p.transient), p.reliable ? "1" : "0",
                 CsvTable::num(p.wall), CsvTable::num(p.psteps),
                 CsvTable::num(std::fabs(p.V - pts.back().V)), CsvTable::num(cut_t),
                 CsvTable::num(p.se_fixed_cut)});
      if (std::isfinite(p.se_fixed_cut)) {
        production.push_back(p.T - cut_t);
        se_fixed.push_back(p.se_fixed_cut);
      }
      if (p.T >= 4000) {
        Ts.push_back(p.T);
        ses.push_back(p.se);
      }
      if (std::fabs(p.T - 8000.0) < 100.0) s.default_index = static_cast<int>(s.cost.size());
      s.cost.push_back(p.wall);
      s.error.push_back(p.se / p.V);
    }
    const double order = observed_order(Ts, ses);
    std::string line;
    for (const Point& p : pts)
      line += " " + fmt(p.T, 5) + ": " + fmt(100.0 * p.se / p.V, 2) + "%" + (p.reliable ? "" : "*");
    const double order_fixed = observed_order(production, se_fixed);
    std::printf(
        "  %s V = %.4f, wall %.0f s; se(V)/V at T (t0) =%s; se ~ T^%s (T >= 4000); with the cut "
        "fixed at "
        "%.0f t0: se ~ (T - cut)^%s\n",
        r.task.c_str(), pts.back().V, wall, line.c_str(), order_text(order).c_str(), cut_t,
        order_text(order_fixed).c_str());
    const auto m = CacheReader::json_attribute(r.path, "granudrag_manifest");
    const auto params =
        m.is_object() && m.contains("params") ? m["params"] : nlohmann::json::object();
    const double n_intruders = params.value("scene.N_intruder", 2.0);
    std::string label = "F = " + fmt(data->scalar("F_drag"), 3) +
                        ", \\Delta = " + fmt(params.value("scene.Delta", 20.0), 3) +
                        "d, \\mu_b = " + fmt(params.value("bottom.mu_b", 0.2), 2);
    if (n_intruders != 2.0) label += ", " + fmt(n_intruders, 1) + " intruders";
    s.label = label + ": order " + order_text(order) + " in T (T \\geq 4000)";
    // The six fastest two-intruder runs are drawn; every run is in the table.
    if (series.size() < 6 && n_intruders == 2.0) series.push_back(s);
  }
  std::printf(
      "  (* = the Sokal window did not converge or N_eff < 10: that error bar is not reliable)\n");
  table.write(o.out / "runlength.csv");
  bench::plot_error_against_cost(
      o.out / "runlength.png",
      "Run length: se(V)/V of run prefixes (marked: 8000 t_0, the paper's min\\_time)",
      "wall time (s, share of the run's sidecar)", "se(V) / V", series);
}

}  // namespace

void study_runlength(const Options& o, const CacheReader& cache) {
  study_runlength_impl(o, cache);
}

}  // namespace granudrag::bench::accuracy
