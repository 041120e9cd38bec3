// study_steady: what V(t) does in the long drag runs of a study config
// (configs/steady-study.yaml; docs/steady-state.md). Not a benchmark: it
// reads the cache that `granudrag run` filled and computes nothing.
//
// For every drag task of the config's experiments named long_*:
//  * V over consecutive windows of --window t0 (displacement / time of the
//    lead intruder), and the relaxation time t_s: the start of the first
//    window after which every window mean stays within --band (relative)
//    of the mean of the last quarter of the run;
//  * the drift of the last half: the slope of a straight line through the
//    window means of the second half, as a change of V per 1e4 t0 relative
//    to V, with its standard error from the fit's residuals;
//  * the laps: distance travelled over Lx when the run reached t_s;
//  * from the final state at the end of the run and from that of the same
//    point's shorter run (drag.min_time, drag.max_time of configs/paper.yaml,
//    or --compare-min / --compare-max; found in the same cache when it was
//    computed):
//    the entrained band (the y-range where the disks' mean vx, in bins of
//    1 d, exceeds V/2), the packing fraction ahead of the pair
//    (R < x - x_I < R + 10 d, |y| < y_max + R over the intruders' rows),
//    and the mean |omega| of the mobile disks.
// It writes steady_windows.csv and steady_runs.csv and v_of_t.png (the
// window means over the last quarter's mean) into --out.
//
//   study_steady CONFIG [--cache DIR] [--out DIR] [--window T] [--band B]
//                [--paper CONFIG] [--compare-min T] [--compare-max T]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "accuracy_util.h"
#include "io/config.h"
#include "model/parameters.h"
#include "pipeline/graph.h"
#include "pipeline/stage.h"
#include "pipeline/store.h"
#include "render/render.h"

using namespace granudrag;
namespace fs = std::filesystem;

namespace {

struct StateObservables {
  bool present = false;
  double band_lo = NAN, band_hi = NAN;  // y-range of the entrained band, d
  double phi_ahead = NAN;               // packing fraction ahead of the pair
  double spin = NAN;                    // mean |omega| of the mobile disks, 1/t0
};

// Observables of a final state stored under final_state/ of a drag artifact.
StateObservables observe(const io::ArtifactData& a, double V) {
  StateObservables o;
  if (!a.has("final_state/x")) return o;
  o.present = true;
  const auto& x = a.f64("final_state/x");
  const auto& y = a.f64("final_state/y");
  const auto& vx = a.f64("final_state/vx");
  const auto& r = a.f64("final_state/radius");
  const auto& kind = a.i64("final_state/kind");
  const double lx = a.scalar("final_state/lx");
  const std::size_t n = x.size();
  // Intruders: kind 2, last.
  std::vector<std::size_t> intruders;
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == 2) intruders.push_back(i);
  const double R = intruders.empty() ? 5.0 : r[intruders.front()];
  double ymax = -1e300, ymin = 1e300;
  for (std::size_t i : intruders) {
    ymax = std::max(ymax, y[i]);
    ymin = std::min(ymin, y[i]);
  }
  const double xI = intruders.empty() ? 0.0 : x[intruders.front()];
  // Band: mean vx of mobile disks in 1 d bins of y.
  double ylo = 1e300, yhi = -1e300;
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == 0) {
      ylo = std::min(ylo, y[i]);
      yhi = std::max(yhi, y[i]);
    }
  const int bins = std::max(1, static_cast<int>(std::ceil(yhi - ylo)));
  std::vector<double> sum(bins, 0.0), cnt(bins, 0.0);
  double spin = 0.0, mobile = 0.0;
  static const std::vector<double> no_spin;
  const std::vector<double>& omega =
      a.has("final_state/omega") ? a.f64("final_state/omega") : no_spin;
  const bool has_omega = omega.size() == n;
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == 0) {
      const int b = std::min(bins - 1, static_cast<int>((y[i] - ylo)));
      sum[b] += vx[i];
      cnt[b] += 1.0;
      if (has_omega) spin += std::fabs(omega[i]);
      mobile += 1.0;
    }
  for (int b = 0; b < bins; ++b)
    if (cnt[b] > 0 && sum[b] / cnt[b] > 0.5 * V) {
      o.band_lo = std::isnan(o.band_lo) ? ylo + b : std::min(o.band_lo, ylo + b);
      o.band_hi = std::isnan(o.band_hi) ? ylo + b + 1 : std::max(o.band_hi, ylo + b + 1.0);
    }
  o.spin = has_omega && mobile > 0 ? spin / mobile : NAN;
  // Packing fraction ahead: disk areas whose centres lie in the box (a
  // centre count, good to the boundary layer of one radius).
  double area = 0.0;
  const double x0 = R, x1 = R + 10.0, y0 = ymin - R, y1 = ymax + R;
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] == 2) continue;
    double dx = x[i] - xI;
    dx -= lx * std::floor(dx / lx);  // [0, lx)
    if (dx > x0 && dx < x1 && y[i] > y0 && y[i] < y1) area += std::numbers::pi * r[i] * r[i];
  }
  // Remove the intruders' own area from the box (none: the box starts at R).
  o.phi_ahead = area / ((x1 - x0) * (y1 - y0));
  return o;
}

std::string num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "nan";
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: study_steady CONFIG [--cache DIR] [--out DIR] [--window T] [--band B] "
                 "[--paper CONFIG]\n");
    return 2;
  }
  std::string config_path = argv[1];
  fs::path cache = std::getenv("GRANUDRAG_CACHE") ? std::getenv("GRANUDRAG_CACHE") : "cache";
  fs::path out = "out/steady-study";
  std::string paper_path = "configs/paper.yaml";
  double window = 5000.0, band = 0.02, cmp_min = NAN, cmp_max = NAN;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--cache")
      cache = v;
    else if (a == "--out")
      out = v;
    else if (a == "--window")
      window = std::stod(v);
    else if (a == "--band")
      band = std::stod(v);
    else if (a == "--paper")
      paper_path = v;
    else if (a == "--compare-min")
      cmp_min = std::stod(v);
    else if (a == "--compare-max")
      cmp_max = std::stod(v);
    else {
      std::fprintf(stderr, "study_steady: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  fs::create_directories(out);
  const io::Config cfg = io::load_config(config_path, model::paper_schema());
  const io::Config paper = io::load_config(paper_path, model::paper_schema());
  if (std::isnan(cmp_min)) cmp_min = paper.real("drag.min_time");
  if (std::isnan(cmp_max)) cmp_max = paper.real("drag.max_time");
  std::printf("short runs compared: drag.min_time %g, drag.max_time %g\n", cmp_min, cmp_max);
  std::vector<std::string> targets;
  for (const auto& [name, e] : cfg.experiments())
    if (name.rfind("long_", 0) == 0) targets.push_back(name);
  auto graph = pipeline::TaskGraph::build(cfg, targets);
  pipeline::ArtifactStore store(cache);
  const pipeline::Stage* drag_stage = pipeline::find_stage("drag");

  bench::CsvTable windows({"run", "t_start", "t_end", "V", "V_over_plateau", "laps"});
  bench::CsvTable runs({"run", "duration", "plateau_V", "t_settle", "t_095", "t_098",
                        "window_scatter", "laps_at_settle", "drift_per_1e4_t0", "drift_err",
                        "V_at_16000", "short_run_end", "band_short", "band_end", "phi_ahead_short",
                        "phi_ahead_end", "spin_short", "spin_end"});
  std::vector<bench::PlotSeries> curves;
  for (const auto& t : graph.tasks()) {
    if (t->stage->name() != "drag") continue;
    auto a = store.load("drag", t->key);
    if (!a) {
      std::printf("%s: not in %s (run granudrag run %s first)\n", t->label.c_str(), cache.c_str(),
                  config_path.c_str());
      continue;
    }
    std::string run = t->label;  // a CSV cell: no commas
    std::replace(run.begin(), run.end(), ',', ' ');
    const auto& time = a->f64("time");
    const auto& xs = a->f64("intruder_x");
    const std::size_t k = xs.size() / time.size();
    const double lx = a->scalar("final_state/lx");
    auto lead = [&](std::size_t i) { return xs[i * k]; };
    const std::size_t N = time.size();
    const double T = time.back();
    // Window means.
    std::vector<double> wt, wv;
    for (double t0 = 0.0; t0 + window <= T + 1e-9; t0 += window) {
      const auto i0 =
          static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), t0) - time.begin());
      const auto i1 = static_cast<std::size_t>(
          std::lower_bound(time.begin(), time.end(), t0 + window) - time.begin());
      if (i1 >= N || i1 <= i0) break;
      wt.push_back(0.5 * (time[i0] + time[i1]));
      wv.push_back((lead(i1) - lead(i0)) / (time[i1] - time[i0]));
    }
    if (wv.size() < 4) continue;
    const std::size_t q = wv.size() - std::max<std::size_t>(1, wv.size() / 4);
    double plateau = 0.0;
    for (std::size_t i = q; i < wv.size(); ++i) plateau += wv[i];
    plateau /= static_cast<double>(wv.size() - q);
    std::size_t settle = wv.size();
    for (std::size_t i = wv.size(); i-- > 0;) {
      if (std::fabs(wv[i] - plateau) > band * plateau) break;
      settle = i;
    }
    const double t_settle = settle < wv.size() ? wt[settle] - 0.5 * window : NAN;
    // The end of the first window whose mean reaches 0.95 and 0.98 of the
    // plateau, and the scatter of the window means over the second half.
    auto reach = [&](double f) {
      for (std::size_t i = 0; i < wv.size(); ++i)
        if (wv[i] >= f * plateau) return wt[i] + 0.5 * window;
      return std::numeric_limits<double>::quiet_NaN();
    };
    const double t95 = reach(0.95), t98 = reach(0.98);
    double mean2 = 0.0, var2 = 0.0;
    const std::size_t h = wv.size() / 2;
    for (std::size_t i = h; i < wv.size(); ++i) mean2 += wv[i] / plateau;
    mean2 /= static_cast<double>(wv.size() - h);
    for (std::size_t i = h; i < wv.size(); ++i) var2 += std::pow(wv[i] / plateau - mean2, 2);
    const double scatter = std::sqrt(var2 / static_cast<double>(wv.size() - h - 1));
    double laps_settle = NAN;
    if (settle < wv.size()) {
      const auto i = static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), t_settle) -
                                              time.begin());
      laps_settle = (lead(std::min(i, N - 1)) - lead(0)) / lx;
    }
    // Linear drift of the second half.
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
    for (std::size_t i = wv.size() / 2; i < wv.size(); ++i) {
      sx += wt[i];
      sy += wv[i];
      sxx += wt[i] * wt[i];
      sxy += wt[i] * wv[i];
      m += 1;
    }
    const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx);
    const double icpt = (sy - slope * sx) / m;
    double res = 0;
    for (std::size_t i = wv.size() / 2; i < wv.size(); ++i)
      res += std::pow(wv[i] - (icpt + slope * wt[i]), 2);
    const double slope_err = m > 2 ? std::sqrt(res / (m - 2) / (sxx - sx * sx / m)) : NAN;
    // V over the window that ends at 16000 t0 (the paper profile's run
    // length before the study).
    double v16 = NAN;
    if (T >= 16000.0) {
      const auto i0 = static_cast<std::size_t>(
          std::lower_bound(time.begin(), time.end(), 16000.0 - window) - time.begin());
      const auto i1 = static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), 16000.0) -
                                               time.begin());
      if (i1 < N && i1 > i0) v16 = (lead(i1) - lead(i0)) / (time[i1] - time[i0]);
    }
    // The paper profile's run of the same point.
    io::Config pc =
        t->config.with({{"drag.min_time", cmp_min}, {"drag.max_time", cmp_max}}, "short run");
    pipeline::TaskGraph g2;
    const pipeline::Task& pt = g2.add(*drag_stage, pc);
    auto pa = store.load("drag", pt.key);
    const StateObservables s16 = pa ? observe(*pa, plateau) : StateObservables{};
    const StateObservables send = observe(*a, plateau);
    for (std::size_t i = 0; i < wv.size(); ++i) {
      const auto j = static_cast<std::size_t>(
          std::lower_bound(time.begin(), time.end(), wt[i] + 0.5 * window) - time.begin());
      windows.row({run, num(wt[i] - 0.5 * window, 6), num(wt[i] + 0.5 * window, 6), num(wv[i], 5),
                   num(wv[i] / plateau, 4), num((lead(std::min(j, N - 1)) - lead(0)) / lx, 4)});
    }
    auto band_text = [](const StateObservables& o) {
      return o.present ? num(o.band_lo, 3) + ".." + num(o.band_hi, 3) : std::string("-");
    };
    runs.row({run, num(T, 6), num(plateau, 5), num(t_settle, 5), num(t95, 5), num(t98, 5),
              num(scatter, 3), num(laps_settle, 3), num(slope * 1e4 / plateau, 3),
              num(slope_err * 1e4 / plateau, 2), num(v16, 5),
              pa ? num(pa->f64("time").back(), 6) : std::string("-"), band_text(s16),
              band_text(send), num(s16.phi_ahead, 3), num(send.phi_ahead, 3), num(s16.spin, 3),
              num(send.spin, 3)});
    std::printf(
        "%s: plateau V = %.5f (last quarter), settles (within %.0f%%) at t = %s t0 after %s laps; "
        "second-half drift %s +- %s per 1e4 t0; V over the window ending at 16000 t0 = %s (%s of "
        "the plateau); 0.95 of "
        "it by %s t0, 0.98 by %s t0; window scatter %s\n",
        t->label.c_str(), plateau, 100 * band, num(t_settle, 5).c_str(),
        num(laps_settle, 3).c_str(), num(slope * 1e4 / plateau, 3).c_str(),
        num(slope_err * 1e4 / plateau, 2).c_str(), num(v16, 4).c_str(),
        num(v16 / plateau, 3).c_str(), num(t95, 5).c_str(), num(t98, 5).c_str(),
        num(scatter, 2).c_str());
    std::printf(
        "    band |vx| > V/2: %s (end of the short run, %s t0) -> %s (end); phi ahead %s -> %s; "
        "mean |omega| %s -> %s\n",
        band_text(s16).c_str(), pa ? num(pa->f64("time").back(), 6).c_str() : "-",
        band_text(send).c_str(), num(s16.phi_ahead, 3).c_str(), num(send.phi_ahead, 3).c_str(),
        num(s16.spin, 3).c_str(), num(send.spin, 3).c_str());
    bench::PlotSeries c;
    c.label = t->label;
    c.cost = wt;
    for (double v : wv) c.error.push_back(v / plateau);
    curves.push_back(c);
  }
  windows.write(out / "steady_windows.csv");
  runs.write(out / "steady_runs.csv");
  if (curves.empty()) {
    std::printf("no long drag run of %s in %s: nothing to plot\n", config_path.c_str(),
                cache.c_str());
    return 1;
  }
  // V(t)/plateau against t, linear axes.
  {
    using namespace render;
    Canvas canvas(6.0, 4.0, 150.0);
    const Rect page = canvas.bounds();
    canvas.text({0.5 * (page.x0 + page.x1), 4.0},
                "V over " + num(window, 4) + " t0 windows / mean of the last quarter",
                TextStyle(8.0, HAlign::center, VAlign::top));
    Panel p(canvas, page);
    double tmax = 0;
    for (const auto& c : curves) tmax = std::max(tmax, c.cost.empty() ? 0.0 : c.cost.back());
    p.x_axis(0.0, tmax * 1.02).y_axis(0.4, 1.15).x_label("t / t_0").y_label("V / V_{plateau}");
    p.fit_into(Rect{page.x0 + 3.0, page.y0 + 18.0, page.x1 - 6.0, page.y1 - 3.0});
    const Color palette[] = {colors::blue,   colors::red, colors::green, colors::orange,
                             colors::purple, colors::sky, colors::gray,  colors::black};
    std::vector<LegendEntry> legend;
    for (std::size_t i = 0; i < curves.size(); ++i) {
      const Stroke s(palette[i % 8], 0.9);
      p.line(curves[i].cost, curves[i].error, s);
      legend.push_back({curves[i].label, std::nullopt, s});
    }
    const double xs[2] = {16000.0, 16000.0}, ys[2] = {0.4, 1.15};
    p.line(xs, ys, Stroke(colors::gray, 0.5));
    p.draw_axes();
    LegendStyle ls;
    ls.box = true;
    p.legend(legend, Corner::bottom_right, ls);
    Image img = canvas.render();
    img.dpi = canvas.dpi();
    write_png(img, (out / "v_of_t.png").string());
  }
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
