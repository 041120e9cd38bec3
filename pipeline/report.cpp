// The reproduction report (pipeline/report.h): one row per number the paper
// states, ours read from the cached artifacts of the config.
//
// Where the numbers come from (the same points the figures draw):
//   size            the size task at the base point (App. A)
//   e_n             a head-on two-disk collision run here (Sec. 2)
//   yield           the points of fig4_yield (Fig. 4, Sec. 3.1)
//   F-V orderings   the steady points of fig2_delta, fig2_phi, figA1_three
//                   (Figs. 2, A.1), grouped like the figures: one series per
//                   (N_intruder, Delta, phi), one point per force
//   static scene    the stress point of stress_fields (its seeds at rest)
//   Airy fit, lift  the fit point of stress_fields (Figs. 6-9), and the lift
//                   of the moving steady runs
// The speed orderings, number text, costs and writers: report_orderings.cpp,
// report_text.cpp, report_cost.cpp, report_write.cpp (report_detail.h).
#include "pipeline/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include "analysis/airy_stress.h"
#include "dem/collision.h"
#include "dem/dem.h"
#include "pipeline/dem_bridge.h"
#include "pipeline/report_detail.h"
#include "pipeline/stage.h"

namespace granudrag::pipeline {

namespace {

using namespace report_detail;

// ---- the builder ----------------------------------------------------------------

class ReportBuilder {
 public:
  ReportBuilder(const io::Config& config, const std::string& path, ArtifactStore& store)
      : config_(config), store_(store), graph_(TaskGraph::build(config, {})) {
    report_.config_path = path;
    report_.profile = profile_of(path);
  }

  Report build() {
    size_rows();
    restitution_row();
    yield_rows();
    speed_rows();
    fit_rows();
    report_.rows.assign(std::make_move_iterator(rows_.begin()),
                        std::make_move_iterator(rows_.end()));
    return std::move(report_);
  }

 private:
  // ---- plumbing ----
  const io::ArtifactData* load(const Task* t) {
    const std::string id = t->stage->name() + "/" + t->key;
    auto it = loaded_.find(id);
    if (it == loaded_.end()) it = loaded_.emplace(id, store_.load(t->stage->name(), t->key)).first;
    return it->second ? &*it->second : nullptr;
  }

  // The tasks of the points of an experiment targeting `stage` (empty if the
  // config has no such experiment), built as TaskGraph::build builds them.
  std::vector<const Task*> experiment(const std::string& name, const std::string& stage) {
    std::vector<const Task*> out;
    auto it = config_.experiments().find(name);
    const Stage* s = find_stage(stage);
    if (it == config_.experiments().end() || it->second.target != stage || !s) return out;
    const io::Experiment& e = it->second;
    for (const auto& point : e.points())
      out.push_back(
          &graph_.add(*s, config_.with(point, e.location.str() + " (experiment " + e.name + ")")));
    return out;
  }

  std::string not_computed(const std::string& why = "") const {
    std::string run = report_.profile.empty() ? "granudrag run " + report_.config_path
                                              : "make paper PROFILE=" + report_.profile;
    return "not computed (" + (why.empty() ? "" : why + "; ") + "run " + run + ")";
  }

  int note(const std::string& text) {
    for (std::size_t i = 0; i < report_.notes.size(); ++i)
      if (report_.notes[i] == text) return static_cast<int>(i + 1);
    report_.notes.push_back(text);
    return static_cast<int>(report_.notes.size());
  }

  ReportRow& add(std::string id, std::string quantity, std::string paper, double paper_value,
                 int note_index) {
    ReportRow r;
    r.id = std::move(id);
    r.quantity = std::move(quantity);
    r.paper = std::move(paper);
    r.paper_value = paper_value;
    r.note = note_index;
    r.ours = "—";
    rows_.push_back(std::move(r));  // a deque: earlier rows stay where they are
    return rows_.back();
  }

  static std::string cached_count(std::size_t cached, std::size_t total) {
    if (cached == total) return "";
    return " (" + std::to_string(cached) + " of " + std::to_string(total) + " points cached)";
  }

  // ---- App. A ----
  void size_rows() {
    const int n = note(
        "Size: the `size` artifact at the base point (L, Lx, Ly, N_wall, n_small, n_large). "
        "The paper's Ly = 94.96 d is Eq. (A.7) with L cut to the printed 62.65; ours keeps the "
        "unrounded root. Its N_wall and mobile counts follow from Eq. (A.4) and N = 4000 "
        "(1:1 by number).");
    const Task* t = &graph_.add(*find_stage("size"), config_);
    const io::ArtifactData* a = load(t);
    ReportRow* rows[5] = {
        &add("size.L", "L/d", "62.65…", kPaperLTruncated, n),
        &add("size.Lx", "Lx", "62 d", kPaperLx, n), &add("size.Ly", "Ly", "94.96 d", kPaperLy, n),
        &add("size.N_wall", "N_wall", "2⌊L/d⌋ = 124", 124, n),
        &add("size.N_mobile", "mobile disks", "N − N_wall = 3876 (1:1)", kPaperN - 124, n)};
    if (!a) {
      for (ReportRow* r : rows) r->verdict = not_computed();
      return;
    }
    const ComputeCost cost = compute_cost({t}, store_);
    for (ReportRow* r : rows) r->cost = cost;
    const double L = a->scalar("L"), Lx = a->scalar("Lx"), Ly = a->scalar("Ly");
    const auto N_wall = a->scalar_int("N_wall");
    const auto n_small = a->scalar_int("n_small"), n_large = a->scalar_int("n_large");
    rows[0]->ours = fixed(L, 6);
    rows[0]->ours_value = L;
    // "62.65..." gives the leading digits: ours agrees when it starts with them.
    rows[0]->verdict = L >= kPaperLTruncated && L < kPaperLTruncated + 0.01
                           ? "agrees"
                           : "differs by " + percent((L - kPaperLTruncated) / kPaperLTruncated);
    rows[1]->ours = sig(Lx, 6) + " d";
    rows[1]->ours_value = Lx;
    rows[1]->verdict = numeric_verdict(Lx, Lx, Lx, kPaperLx, 0.0);
    rows[2]->ours = fixed(Ly, 5) + " d";
    rows[2]->ours_value = Ly;
    rows[2]->verdict = numeric_verdict(Ly, Ly, Ly, kPaperLy, 0.005);
    // Eq. (A.7) with the paper's printed (cut) L: is that where its Ly comes from?
    const double Ly_of_cut_L =
        config_.real("scene.aspect_ratio") * kPaperLTruncated * kPaperLTruncated / Lx;
    if (rows[2]->verdict != "agrees" && std::fabs(Ly_of_cut_L - kPaperLy) < 0.005)
      rows[2]->verdict += " (" + signed_sig(Ly - kPaperLy, 2) + " d; Eq. A.7 with L cut to " +
                          sig(kPaperLTruncated, 4) + " gives " + fixed(Ly_of_cut_L, 2) + ")";
    rows[3]->ours = std::to_string(N_wall);
    rows[3]->ours_value = static_cast<double>(N_wall);
    rows[3]->verdict = numeric_verdict(rows[3]->ours_value, kNoValue, kNoValue, 124, 0.0);
    rows[4]->ours = std::to_string(n_small + n_large) + " (" + std::to_string(n_small) +
                    " small + " + std::to_string(n_large) + " large)";
    rows[4]->ours_value = static_cast<double>(n_small + n_large);
    rows[4]->verdict = n_small == n_large ? numeric_verdict(rows[4]->ours_value, kNoValue, kNoValue,
                                                            kPaperN - 124, 0.0)
                                          : "differs: not 1:1";
  }

  // ---- Sec. 2 ----
  void restitution_row() {
    const int n = note(
        "e_n: computed on the spot, not read from the cache: a head-on collision of two small "
        "disks (m_eff = m/2) with the DEM engine (src/dem) at the config's contact law and time "
        "step, bottom friction off, relative speed 0.1 d/t0; e_n = −v_n(after)/v_n(before). A "
        "fixed step starts the contact anywhere inside a step, so the collision is run at 16 "
        "onset phases: ours is their mean, the interval their range. The damped oscillator "
        "gives exp(−π γ/ω) for the config's k_n, η_n.");
    ReportRow& r = add("contact.e_n", "e_n, small–small collision",
                       "4.3e-2 (Sec. 2, for η_t = η_n, k_t = k_n)", kPaperRestitution, n);
    const auto t0 = std::chrono::steady_clock::now();
    ReportContextStage stage;
    NullProgress progress;
    StageContext ctx(stage, config_, {}, progress, 1);
    dem::DynamicsParams p = dynamics_from(ctx, dem::small_small_head_on(0.0, 0.1).scene, 0.0);
    p.bottom_friction = dem::BottomFriction::Off;
    const int phases = 16;
    const dem::PhaseScanResult scan = dem::small_small_restitution_scan(p, 0.1, phases);
    r.cost.on_the_spot = true;
    r.cost.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.cost.threads = {1};
    if (scan.ended != phases) {
      r.verdict = "not resolved (a collision did not end)";
      return;
    }
    const double mean = scan.mean, lo = scan.lo, hi = scan.hi;
    const double analytic = dem::normal_restitution(p.contact, 0.5);
    r.ours_value = mean;
    r.ours_lo = lo;
    r.ours_hi = hi;
    r.ours = sig(mean, 3) + " [" + sig(lo, 3) + ", " + sig(hi, 3) + "] at dt = " + sig(p.dt, 3) +
             " t0 (analytic " + sig(analytic, 3) + "; computed on the spot)";
    r.verdict = numeric_verdict(mean, mean, mean, kPaperRestitution, 0.05e-2);
  }

  // ---- Sec. 3.1, Fig. 4 ----
  struct YieldPoint {
    const Task* task;
    double mu_b, g, delta, F_Y, F_lo, F_hi;
    std::string status;
    std::int64_t probes, creeping;
  };

  std::optional<YieldPoint> yield_point(const Task* t) {
    const io::ArtifactData* a = load(t);
    if (!a) return std::nullopt;
    return YieldPoint{
        t,
        t->config.real("bottom.mu_b"),
        t->config.real("bottom.g"),
        t->config.real("scene.Delta"),
        a->scalar("F_Y"),
        a->scalar("F_lo"),
        a->scalar("F_hi"),
        a->has_attribute("status") ? a->attribute("status") : "",
        static_cast<std::int64_t>(a->f64("probe_force").size()),
        a->has("probes_creeping_on_max_time") ? a->scalar_int("probes_creeping_on_max_time") : 0};
  }

  static std::string bracket_text(double lo, double hi, int digits) {
    return "[" + sig(lo, digits) + ", " + sig(hi, digits) + "]";
  }

  void yield_rows() {
    const int n = note(
        "F_Y: the `yield` artifact of each fig4_yield point (Delta = 15 d): the bracket [F_lo, "
        "F_hi] of the search (largest force at which the pair was stuck, smallest at which it "
        "moved, one packing) and its midpoint F_Y; F_Y/(mu_b m g) divides both by mu_b g "
        "(m = 1, the small-disk mass). \"Nearly constant\" agrees when one value lies in every "
        "bracket. Over packings (yield_seeds: the same search for pack.seed 1, 2, ...): mean "
        "of the midpoints ± its standard error, the interval used for the verdict ± 2 standard "
        "errors. Compute time: the search's probes (replayed from the cache) and their "
        "upstream.");
    const std::vector<const Task*> tasks = experiment("fig4_yield", "yield");
    std::vector<YieldPoint> points;
    for (const Task* t : tasks)
      if (auto p = yield_point(t)) points.push_back(*p);
    std::sort(points.begin(), points.end(),
              [](const YieldPoint& a, const YieldPoint& b) { return a.mu_b < b.mu_b; });
    auto describe = [](const YieldPoint& p, double scale, int digits) {
      std::string s = sig(p.F_Y / scale, digits) + " " +
                      bracket_text(p.F_lo / scale, p.F_hi / scale, digits) + ", " +
                      std::to_string(p.probes) + " probes";
      if (p.status != "done") s += ", search " + p.status;
      if (p.creeping > 0)
        s += ", " + std::to_string(p.creeping) + " counted moving while still creeping at max_time";
      return s;
    };

    // F_Y at the paper's mu_b.
    ReportRow& fy = add("yield.F_Y", "F_Y at μ_b = 0.2, Δ = 15d (k_n d)", "≃ 1.8e-2 (Sec. 3.1)",
                        kPaperYieldForce, n);
    const YieldPoint* at_paper = nullptr;
    bool in_config = false;
    for (const Task* t : tasks)
      in_config = in_config || std::fabs(t->config.real("bottom.mu_b") - kPaperYieldMuB) < 1e-12;
    for (const auto& p : points)
      if (std::fabs(p.mu_b - kPaperYieldMuB) < 1e-12) at_paper = &p;
    if (!at_paper) {
      fy.verdict = in_config ? not_computed() : "not computed (fig4_yield has no μ_b = 0.2)";
    } else {
      fy.ours = describe(*at_paper, 1.0, 3);
      if (std::fabs(at_paper->delta - kPaperYieldDelta) > 1e-12)
        fy.ours += " (at Δ = " + sig(at_paper->delta) + "d)";
      fy.ours_value = at_paper->F_Y;
      fy.ours_lo = at_paper->F_lo;
      fy.ours_hi = at_paper->F_hi;
      fy.verdict =
          numeric_verdict(at_paper->F_Y, at_paper->F_lo, at_paper->F_hi, kPaperYieldForce, 0.05e-2);
      fy.cost = compute_cost({at_paper->task}, store_);
    }

    // F_Y over packings: the yield_seeds experiment (mu_b = 0.2, one search per pack.seed).
    {
      ReportRow& sp = add("yield.F_Y_seeds", "F_Y over packings at μ_b = 0.2, Δ = 15d (k_n d)",
                          "≃ 1.8e-2 (Sec. 3.1; one value)", kPaperYieldForce, n);
      const std::vector<const Task*> seeds = experiment("yield_seeds", "yield");
      std::vector<double> f;
      std::vector<const Task*> used;
      for (const Task* t : seeds)
        if (auto p = yield_point(t); p && std::isfinite(p->F_Y)) {
          f.push_back(p->F_Y);
          used.push_back(t);
        }
      if (seeds.empty()) {
        sp.verdict = "not computed (the config has no yield_seeds experiment)";
      } else if (f.size() < 2) {
        sp.verdict = not_computed(std::to_string(f.size()) + " of " + std::to_string(seeds.size()) +
                                  " packings cached");
      } else {
        double mean = 0.0;
        for (double v : f) mean += v / double(f.size());
        double var = 0.0;
        for (double v : f) var += (v - mean) * (v - mean) / double(f.size() - 1);
        const double sd = std::sqrt(var), se = sd / std::sqrt(double(f.size()));
        const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
        sp.ours = sig(mean, 3) + " ± " + sig(se, 2) + " (standard error; sample sd " + sig(sd, 2) +
                  ", range " + bracket_text(*lo, *hi, 3) + ", " + std::to_string(f.size()) +
                  " packings" +
                  (f.size() < seeds.size() ? " of " + std::to_string(seeds.size()) : "") + ")";
        sp.ours_value = mean;
        sp.ours_lo = mean - 2.0 * se;
        sp.ours_hi = mean + 2.0 * se;
        sp.verdict =
            numeric_verdict(mean, mean - 2.0 * se, mean + 2.0 * se, kPaperYieldForce, 0.05e-2);
        sp.cost = compute_cost(used, store_);
      }
    }

    // F_Y / (mu_b m g) at every mu_b.
    for (const Task* t : tasks) {
      const double mu_b = t->config.real("bottom.mu_b");
      ReportRow& r =
          add("yield.ratio[mu_b=" + sig(mu_b, 6) + "]", "F_Y/(μ_b m g) at μ_b = " + sig(mu_b, 3),
              "≈ 9.2e2 (Fig. 4)", kPaperYieldRatio, n);
      const YieldPoint* p = nullptr;
      for (const auto& q : points)
        if (q.task == t) p = &q;
      if (!p) {
        r.verdict = not_computed();
        continue;
      }
      const double scale = p->mu_b * p->g;
      r.ours = describe(*p, scale, 4);
      r.ours_value = p->F_Y / scale;
      r.ours_lo = p->F_lo / scale;
      r.ours_hi = p->F_hi / scale;
      r.verdict = numeric_verdict(r.ours_value, r.ours_lo, r.ours_hi, kPaperYieldRatio, 5.0);
      r.cost = compute_cost({t}, store_);
    }

    // Nearly constant over mu_b.
    ReportRow& c = add("yield.ratio_constant", "F_Y/(μ_b m g) nearly constant over μ_b",
                       "almost constant (Fig. 4)", kNoValue, n);
    std::vector<const YieldPoint*> bracketed;
    for (const auto& p : points)
      if (std::isfinite(p.F_lo) && std::isfinite(p.F_hi)) bracketed.push_back(&p);
    if (bracketed.size() < 2) {
      c.verdict = tasks.size() < 2 ? "not computed (fig4_yield has fewer than two μ_b)"
                                   : not_computed("fewer than two bracketed μ_b cached");
    } else {
      double common_lo = -INFINITY, common_hi = INFINITY, mid_lo = INFINITY, mid_hi = -INFINITY;
      std::vector<const Task*> used;
      for (const YieldPoint* p : bracketed) {
        const double s = p->mu_b * p->g;
        common_lo = std::max(common_lo, p->F_lo / s);
        common_hi = std::min(common_hi, p->F_hi / s);
        mid_lo = std::min(mid_lo, p->F_Y / s);
        mid_hi = std::max(mid_hi, p->F_Y / s);
        used.push_back(p->task);
      }
      c.ours = sig(mid_lo, 4) + " to " + sig(mid_hi, 4) +
               " over μ_b = " + sig(bracketed.front()->mu_b) + " to " +
               sig(bracketed.back()->mu_b) + " (" + std::to_string(bracketed.size()) +
               " searches; midpoints vary by " + percent(mid_hi / mid_lo - 1.0).substr(1) + ")";
      c.ours_value = 0.5 * (mid_lo + mid_hi);
      c.ours_lo = mid_lo;
      c.ours_hi = mid_hi;
      c.verdict =
          common_lo <= common_hi
              ? "agrees (every bracket contains " + bracket_text(common_lo, common_hi, 3) + ")"
              : "differs: no value lies in every bracket (midpoints vary by " +
                    percent(mid_hi / mid_lo - 1.0).substr(1) + ")";
      c.cost = compute_cost(used, store_);
    }

    // Independent of Delta: yield searches at several Delta and one mu_b, on
    // the base packing; the same search on other packings (at one Delta)
    // gives the spread that a change with Delta is held against, since one
    // search's bracket (a few per cent) is narrower than the packings' spread.
    ReportRow& d = add("yield.delta_independent", "F_Y nearly independent of Δ (yield searches)",
                       "almost unchanged for Δ (Sec. 3.1, Fig. 2)", kNoValue, n);
    // The searches of the paper's yield experiments only: other studies'
    // searches (the extensions' boxes) are other boxes, not other Delta.
    std::map<double, std::vector<const Task*>> by_mu_b;  // yield tasks of every Delta
    std::set<const Task*> seen;
    for (const char* e : {"fig4_yield", "yield_delta", "yield_seeds"})
      for (const Task* t : experiment(e, "yield"))
        if (seen.insert(t).second) by_mu_b[t->config.real("bottom.mu_b")].push_back(t);
    const auto base_seed = config_.integer("pack.seed");
    bool several = false;
    for (auto& [mu_b, ts] : by_mu_b) {
      std::set<double> deltas;
      for (const Task* t : ts)
        if (t->config.integer("pack.seed") == base_seed)
          deltas.insert(t->config.real("scene.Delta"));
      if (deltas.size() < 2) continue;
      several = true;
      std::vector<std::string> parts;
      std::vector<const Task*> used;
      std::vector<double> mids;                     // base packing, one per Delta
      std::map<double, std::vector<double>> seeds;  // Delta -> midpoints over packings
      for (const Task* t : ts) {
        auto p = yield_point(t);
        if (!p || !std::isfinite(p->F_lo) || !std::isfinite(p->F_hi)) continue;
        const double mid = 0.5 * (p->F_lo + p->F_hi);
        seeds[p->delta].push_back(mid);
        used.push_back(t);
        if (t->config.integer("pack.seed") != base_seed) continue;
        parts.push_back("Δ = " + sig(p->delta) + "d: " + bracket_text(p->F_lo, p->F_hi, 3));
        mids.push_back(mid);
      }
      if (mids.size() < 2) {
        d.verdict = not_computed("fewer than two of its searches cached");
        break;
      }
      auto sd = [](const std::vector<double>& v) {
        double m = 0, q = 0;
        for (double x : v) m += x;
        m /= double(v.size());
        for (double x : v) q += (x - m) * (x - m);
        return std::sqrt(q / double(v.size() - 1));
      };
      const std::vector<double>* packs = nullptr;
      double packs_delta = 0;
      for (const auto& [dl, v] : seeds)
        if (v.size() >= 3 && (!packs || v.size() > packs->size())) {
          packs = &v;
          packs_delta = dl;
        }
      const double sd_delta = sd(mids);
      d.ours = "μ_b = " + sig(mu_b) + ": " + join(parts, "; ") + "; sd over Δ " + sig(sd_delta, 2);
      if (packs) {
        const double sd_pack = sd(*packs);
        d.ours += ", over " + std::to_string(packs->size()) +
                  " packings at Δ = " + sig(packs_delta) + "d " + sig(sd_pack, 2);
        d.verdict = sd_delta <= 2.0 * sd_pack
                        ? "agrees: the change with Δ is within twice the packings' spread"
                        : "differs: F_Y changes with Δ beyond twice the packings' spread";
      } else {
        double lo = -INFINITY, hi = INFINITY;
        for (const Task* t : used) {
          auto p = yield_point(t);
          lo = std::max(lo, p->F_lo);
          hi = std::min(hi, p->F_hi);
        }
        d.verdict = lo <= hi ? "agrees (brackets overlap)"
                             : "differs: brackets do not overlap (no packing spread to compare)";
      }
      d.cost = compute_cost(used, store_);
      break;
    }
    if (!several) d.verdict = "not computed (the config's yield searches are all at one Δ)";
  }

  // ---- Figs. 2, A.1 and the lift ----
  std::vector<SteadyPoint> steady_points(const std::vector<const Task*>& tasks,
                                         std::size_t* cached) {
    std::vector<SteadyPoint> out;
    for (const Task* t : tasks) {
      const io::ArtifactData* a = load(t);
      if (!a) continue;
      SteadyPoint p;
      p.task = t;
      p.n_intruder = static_cast<int>(t->config.integer("scene.N_intruder"));
      p.delta = p.n_intruder > 1 ? t->config.real("scene.Delta") : 0.0;
      p.phi = t->config.real("scene.phi");
      p.force = a->scalar("F_drag");
      p.stuck = a->has_attribute("state") && a->attribute("state") == "stuck";
      p.quality = a->has_attribute("quality") ? a->attribute("quality") : "";
      p.steady = p.quality == "steady";
      p.duration = a->has("duration") ? a->scalar("duration") : 0.0;
      p.v = p.stuck ? 0.0 : a->scalar("V");
      p.v_error = p.stuck ? 0.0 : a->scalar("V_error");
      if (a->has("lift")) p.lift = a->f64("lift");
      if (a->has("lift_error")) p.lift_error = a->f64("lift_error");
      out.push_back(std::move(p));
    }
    if (cached) *cached = out.size();
    return out;
  }

  static std::map<SeriesKey, Series> group(const std::vector<SteadyPoint>& points) {
    std::map<SeriesKey, Series> out;
    for (const auto& p : points) out[{p.n_intruder, p.delta, p.phi}].emplace(p.force, p);
    return out;
  }

  static std::vector<const Task*> tasks_of(const std::vector<const Series*>& series) {
    std::vector<const Task*> out;
    for (const Series* s : series)
      for (const auto& [f, p] : *s) out.push_back(p.task);
    return out;
  }

  void speed_rows() {
    const int n = note(
        "F–V orderings: the `steady` artifacts of the points of fig2_delta, fig2_phi and "
        "figA1_three, grouped as Figs. 2 and A.1 group them (one series per N_intruder, Δ, φ). At "
        "each force present in two series the speeds are compared with their standard errors: "
        "the ordering holds when the difference exceeds 2σ (σ the two errors in quadrature), is "
        "reversed below −2σ, and is within 2σ between; a stuck run counts as V = 0. V is the "
        "MSER-truncated mean, which for runs flagged accelerating is a lower bound.");
    std::vector<const Task*> delta_tasks = experiment("fig2_delta", "steady");
    std::vector<const Task*> phi_tasks = experiment("fig2_phi", "steady");
    std::vector<const Task*> three_tasks = experiment("figA1_three", "steady");
    std::size_t delta_cached = 0, phi_cached = 0, three_cached = 0;
    const std::vector<SteadyPoint> delta_points = steady_points(delta_tasks, &delta_cached);
    const std::vector<SteadyPoint> phi_points = steady_points(phi_tasks, &phi_cached);
    const std::vector<SteadyPoint> three_points = steady_points(three_tasks, &three_cached);
    std::vector<SteadyPoint> two_points = delta_points;  // a task in both experiments once
    for (const auto& p : phi_points)
      if (std::none_of(delta_points.begin(), delta_points.end(),
                       [&](const SteadyPoint& q) { return q.task == p.task; }))
        two_points.push_back(p);
    const auto delta_series = group(delta_points);
    const auto two_series = group(two_points);
    const double base_phi = config_.real("scene.phi");

    // How many moving points of Figs. 2 and A.1 have a steady V.
    {
      ReportRow& r = add("fv.converged", "moving points with a steady V (Figs. 2, A.1)",
                         "steady speeds (Sec. 3.1)", kNoValue, n);
      std::vector<const Task*> single_tasks = experiment("fig2_single", "steady");
      std::size_t single_cached = 0;
      std::vector<SteadyPoint> all = two_points;
      for (const auto& p : steady_points(single_tasks, &single_cached)) all.push_back(p);
      for (const auto& p : three_points) all.push_back(p);
      std::vector<std::string> parts, unsteady;
      std::vector<const Series*> used;
      std::size_t moving = 0, steady = 0;
      std::vector<double> rel, len;  // se/V and run length of the steady points
      const auto series = group(all);
      for (const auto& [key, s] : series) {
        std::size_t m = 0, k = 0;
        const int ni = std::get<0>(key);
        const std::string name = ni == 1   ? "one"
                                 : ni == 3 ? "three"
                                           : "Δ = " + sig(std::get<1>(key)) + "d";
        for (const auto& [f, p] : s) {
          if (p.stuck) continue;
          ++m;
          if (p.steady) {
            ++k;
            if (p.v > 0) rel.push_back(p.v_error / p.v);
            len.push_back(p.duration);
          } else {
            unsteady.push_back(
                name + (std::get<2>(key) != base_phi ? ", φ = " + sig(std::get<2>(key)) : "") +
                ", F = " + sig(f) + " (" + p.quality + " after " + fixed(p.duration, 0) +
                " t0, V = " + sig(p.v, 2) + " ± " + sig(p.v_error, 1) + ")");
          }
        }
        parts.push_back(name +
                        (std::get<2>(key) != base_phi ? ", φ = " + sig(std::get<2>(key)) : "") +
                        ": " + std::to_string(k) + "/" + std::to_string(m));
        moving += m;
        steady += k;
        used.push_back(&s);
      }
      if (moving == 0) {
        r.verdict = not_computed("no moving point cached");
      } else {
        const double share = static_cast<double>(steady) / static_cast<double>(moving);
        r.ours = std::to_string(steady) + " of " + std::to_string(moving) + " (" +
                 fixed(100.0 * share, 0) + "%): " + join(parts, "; ");
        if (!rel.empty() && !len.empty()) {
          std::sort(rel.begin(), rel.end());
          std::sort(len.begin(), len.end());
          r.ours += "; steady points: se/V median " + sig(100.0 * rel[rel.size() / 2], 2) + "% (" +
                    sig(100.0 * rel.front(), 2) + "–" + sig(100.0 * rel.back(), 2) + "%), after " +
                    fixed(len.front(), 0) + "–" + fixed(len.back(), 0) + " t0";
        }
        if (!unsteady.empty()) r.ours += "; not steady: " + join(unsteady, ", ");
        r.ours_value = share;
        r.verdict = share >= 0.9 ? "agrees (at least 90% steady)"
                                 : "differs: " + std::to_string(moving - steady) +
                                       " moving points without a steady V";
        r.cost = compute_cost(tasks_of(used), store_);
      }
    }

    // Delta independence of F_Y from the curves: stuck/moving per Delta.
    {
      ReportRow& r = add("fv.yield_bracket_delta",
                         "F_Y nearly independent of Δ (stuck/moving along the F–V curves)",
                         "almost unchanged for Δ (Sec. 3.1, Fig. 2)", kNoValue, n);
      std::vector<std::string> parts;
      std::vector<const Series*> used;
      double lo = -INFINITY, hi = INFINITY;
      for (const auto& [key, s] : delta_series) {
        if (std::get<0>(key) != 2 || std::get<2>(key) != base_phi) continue;
        double stuck_max = -INFINITY, moving_min = INFINITY;
        for (const auto& [f, p] : s) {
          if (p.stuck)
            stuck_max = std::max(stuck_max, f);
          else
            moving_min = std::min(moving_min, f);
        }
        parts.push_back("Δ = " + sig(std::get<1>(key)) + "d: (" +
                        (std::isfinite(stuck_max) ? sig(stuck_max, 4) : "—") + ", " +
                        (std::isfinite(moving_min) ? sig(moving_min, 4) : "—") + "]");
        lo = std::max(lo, stuck_max);
        hi = std::min(hi, moving_min);
        used.push_back(&s);
      }
      if (used.size() < 2) {
        r.verdict = delta_tasks.empty() ? "not computed (no fig2_delta in the config)"
                    : delta_cached < delta_tasks.size() ? not_computed("fewer than two Δ cached")
                                                        : "not computed (fig2_delta has one Δ)";
      } else {
        r.ours = join(parts, "; ") + cached_count(delta_cached, delta_tasks.size());
        // Brackets that touch (one Δ stuck where another moves, no force
        // between) cannot tell "nearly unchanged" from a change: the grid is
        // too coarse there, and one packing per Δ spreads F_Y by a few per cent.
        r.verdict = lo < hi ? "agrees (the brackets overlap)"
                    : lo == hi
                        ? "consistent within the grid: the brackets touch at F = " + sig(lo, 4) +
                              " (one packing per Δ)"
                        : "differs: the brackets do not overlap";
        r.cost = compute_cost(tasks_of(used), store_);
      }
    }

    // V larger for smaller Delta at fixed F.
    {
      ReportRow& r = add("fv.order_delta", "V larger for smaller Δ at fixed F (Fig. 2)",
                         "V higher as Δ decreases (Sec. 3.1)", kNoValue, n);
      std::vector<const Series*> ordered;  // increasing Delta: decreasing V expected
      std::vector<std::string> deltas;
      for (const auto& [key, s] : delta_series)
        if (std::get<0>(key) == 2 && std::get<2>(key) == base_phi) {
          ordered.push_back(&s);
          deltas.push_back(sig(std::get<1>(key)));
        }
      const OrderingResult o = ordering(ordered);
      if (ordered.size() < 2 || o.forces() == 0) {
        r.verdict = delta_tasks.empty() ? "not computed (no fig2_delta in the config)"
                    : delta_cached < delta_tasks.size()
                        ? not_computed("fewer than two Δ cached at one force")
                        : "not computed (fig2_delta has one Δ)";
      } else {
        r.ours = "Δ = " + join(deltas, ", ") + "d: " + ordering_text(o) +
                 cached_count(delta_cached, delta_tasks.size());
        r.verdict = ordering_verdict(o);
        r.cost = compute_cost(tasks_of(ordered), store_);
      }
    }

    // V smaller for larger phi at fixed F (F_Y grows with phi).
    {
      ReportRow& r = add("fv.order_phi", "V smaller for larger φ at fixed F (Fig. 2)",
                         "F_Y increases with φ, same velocity dependence (Sec. 3.1)", kNoValue, n);
      std::set<double> phi_deltas;
      for (const Task* t : phi_tasks) phi_deltas.insert(t->config.real("scene.Delta"));
      OrderingResult all;
      std::vector<const Series*> used;
      std::vector<std::string> described;
      for (double delta : phi_deltas) {
        std::vector<const Series*> ordered;  // increasing phi: decreasing V expected
        std::vector<std::string> phis;
        for (const auto& [key, s] : two_series)
          if (std::get<0>(key) == 2 && std::get<1>(key) == delta) {
            ordered.push_back(&s);
            phis.push_back(sig(std::get<2>(key)));
          }
        const OrderingResult o = ordering(ordered);
        if (o.forces() == 0) continue;
        all.holds.insert(all.holds.end(), o.holds.begin(), o.holds.end());
        all.reversed.insert(all.reversed.end(), o.reversed.begin(), o.reversed.end());
        all.within.insert(all.within.end(), o.within.begin(), o.within.end());
        used.insert(used.end(), ordered.begin(), ordered.end());
        described.push_back("Δ = " + sig(delta) + "d, φ = " + join(phis, ", ") + ": " +
                            ordering_text(o));
      }
      if (all.forces() == 0) {
        r.verdict = phi_tasks.empty() ? "not computed (no fig2_phi in the config)"
                                      : not_computed("no force cached at two φ");
      } else {
        r.ours = join(described, "; ") +
                 cached_count(delta_cached + phi_cached, delta_tasks.size() + phi_tasks.size());
        r.verdict = ordering_verdict(all);
        r.cost = compute_cost(tasks_of(used), store_);
      }
    }

    // Two against three intruders.
    {
      ReportRow& r =
          add("fv.three_vs_two", "three vs two intruders at fixed F (Fig. A.1)",
              "F_Y almost unchanged; three faster, the more so the faster (App. B)", kNoValue, n);
      OrderingResult all;
      std::vector<std::string> diffs;
      std::vector<const Task*> used;
      double first_diff = kNoValue, last_diff = kNoValue;
      for (const auto& [key3, s3] : group(three_points)) {
        auto it2 = two_series.find({2, std::get<1>(key3), std::get<2>(key3)});
        if (it2 == two_series.end()) continue;
        for (const auto& [f, p3] : s3) {
          auto p2 = it2->second.find(f);
          if (p2 == it2->second.end()) continue;
          const Order o = compare_speeds(p3, p2->second);
          (o == Order::Holds      ? all.holds
           : o == Order::Reversed ? all.reversed
                                  : all.within)
              .push_back(f);
          const double diff = p3.v - p2->second.v;
          if (std::isnan(first_diff)) first_diff = diff;
          last_diff = diff;
          diffs.push_back(signed_sig(diff, 2) + " ± " +
                          sig(std::hypot(p3.v_error, p2->second.v_error), 1) +
                          " (F = " + sig(f, 4) + ")");
          used.push_back(p3.task);
          used.push_back(p2->second.task);
        }
      }
      if (all.forces() == 0) {
        r.verdict = three_tasks.empty() ? "not computed (no figA1_three in the config)"
                                        : not_computed("no force cached for both");
      } else {
        r.ours = "V3 − V2 = " + join(diffs, ", ");
        if (diffs.size() > 1)
          r.ours += std::string("; the difference ") +
                    (last_diff > first_diff ? "grows" : "does not grow") + " with F";
        r.ours += cached_count(three_cached, three_tasks.size());
        r.verdict = !all.reversed.empty()
                        ? "differs: three slower at F = " + force_list(all.reversed)
                    : !all.holds.empty()
                        ? "agrees (three faster beyond 2σ at " + std::to_string(all.holds.size()) +
                              " of " + std::to_string(all.forces()) + " forces)"
                        : "not resolved (within 2σ at every force)";
        r.cost = compute_cost(used, store_);
      }
    }

    // Lift of the moving pair.
    {
      const int ln = note(kLiftNote);
      ReportRow& r = add("lift.moving", "lift sign, moving pair (steady runs)",
                         "attractive (Sec. 4)", kNoValue, ln);
      int attractive = 0, repulsive = 0, unresolved = 0;
      std::vector<double> att_f, rep_f;
      std::vector<const Task*> used;
      for (const auto& p : two_points) {
        if (p.stuck) continue;
        used.push_back(p.task);
        for (std::size_t j = 0; j < p.lift.size() && j < p.lift_error.size(); ++j) {
          if (std::isnan(p.lift[j])) continue;
          if (p.lift[j] > 2.0 * p.lift_error[j]) {
            ++attractive;
            att_f.push_back(p.force);
          } else if (p.lift[j] < -2.0 * p.lift_error[j]) {
            ++repulsive;
            rep_f.push_back(p.force);
          } else {
            ++unresolved;
          }
        }
      }
      const int total = attractive + repulsive + unresolved;
      if (total == 0) {
        r.verdict = delta_tasks.empty() && phi_tasks.empty()
                        ? "not computed (no fig2 experiments in the config)"
                        : not_computed("no moving steady run cached");
      } else {
        auto range = [](std::vector<double> f) {
          std::sort(f.begin(), f.end());
          return f.front() == f.back() ? sig(f.front(), 4)
                                       : sig(f.front(), 4) + " to " + sig(f.back(), 4);
        };
        r.ours = std::to_string(attractive) + " attractive" +
                 (attractive ? " (F = " + range(att_f) + ")" : "") + ", " +
                 std::to_string(repulsive) + " repulsive" +
                 (repulsive ? " (F = " + range(rep_f) + ")" : "") + ", " +
                 std::to_string(unresolved) + " within 2σ, of " + std::to_string(total) +
                 " intruder runs";
        r.verdict = repulsive > 0 ? "differs: repulsive in " + std::to_string(repulsive) + " of " +
                                        std::to_string(total)
                    : attractive > 0 ? "agrees"
                                     : "not resolved (within 2σ everywhere)";
        r.cost = compute_cost(used, store_);
      }
    }
  }

  // ---- Sec. 3.2, 4: the static scene and the Airy fit ----
  static std::string paper_minus(const std::string& s) {
    return !s.empty() && s[0] == '-' ? "−" + s.substr(1) : s;
  }

  // "a ± e" of an artifact's [value, standard error] pair.
  static std::string pair_text(const io::ArtifactData& a, const std::string& name, int digits) {
    const std::vector<double>& v = a.f64(name);
    return plus_minus(v[0], v.size() > 1 ? v[1] : 0.0, digits);
  }

  // The static-scene row from the stress artifact (the fit's upstream).
  void static_scene_row(ReportRow& r, const io::ArtifactData& s) {
    const std::vector<std::int64_t>& is_static = s.i64("seed/static");
    const std::vector<double>& drift = s.f64("seed/intruder_drift");
    const std::vector<double>& settle = s.f64("seed/settle_time");
    const std::int64_t requested = s.scalar_int("seeds_requested");
    double max_drift = 0.0, settle_lo = INFINITY, settle_hi = -INFINITY;
    std::int64_t at_rest = 0;
    std::vector<std::string> creeping;
    for (std::size_t i = 0; i < is_static.size(); ++i) {
      if (is_static[i]) {
        ++at_rest;
        max_drift = std::max(max_drift, drift[i]);
        settle_lo = std::min(settle_lo, settle[i]);
        settle_hi = std::max(settle_hi, settle[i]);
      } else {
        creeping.push_back(sig(drift[i], 2));
      }
    }
    std::string settling = "no settling";
    if (at_rest > 0 && settle_hi > 0.0)
      settling = "after " +
                 (fixed(settle_lo, 0) == fixed(settle_hi, 0)
                      ? fixed(settle_lo, 0)
                      : fixed(settle_lo, 0) + "–" + fixed(settle_hi, 0)) +
                 " t0 of settling";
    r.ours = std::to_string(at_rest) + " of " + std::to_string(requested) + " seeds at rest: " +
             (max_drift > 0.0 ? "drift ≤ " + sig(max_drift, 2) + " d" : "no drift") + " over the " +
             fixed(s.scalar("window"), 0) + " t0 window (tolerance " +
             sig(s.scalar("drift_tolerance"), 2) + " d), " + settling;
    if (!creeping.empty())
      r.ours += "; creeping (drift over the last window): " + join(creeping, ", ") + " d";
    r.ours_value = static_cast<double>(at_rest);
    r.verdict = at_rest == requested ? "agrees"
                                     : "differs: " + std::to_string(requested - at_rest) + " of " +
                                           std::to_string(requested) + " seeds creeping (left out)";
  }

  void fit_rows() {
    const int n = note(
        "Stress fields and the Airy fit: the `stress` artifact of stress_fields (F_drag below "
        "yield) and the `fit` artifact made from it. Static scene: each of the `seeds_requested` "
        "packings settles until its intruders hold still over one averaging window (`window`; "
        "every intruder moves less than `drift_tolerance`), then is averaged over the next "
        "window; a seed not at rest within stress.settle_max_time is creeping and left out of "
        "every average (`seed/static`, `seed/intruder_drift`, `seed/settle_time`). Surface "
        "stresses: σρρ and σρϑ from the contact forces on each intruder spread along the arc "
        "(tractions, so they integrate to the contact force), σϑϑ from the bulk coarse-grained "
        "field on a ring just outside the surface divided by its kernel's material fraction "
        "there. Both intruders are fitted (the lower mirrored onto the upper surface), and "
        "their mean, which gives X, the fields and λ. E = x1 and B1 = x21 of X in units of "
        "F_drag/(πd) and of the intruder's own x load L/(πd) (L = −F_x, its contact force "
        "along x), ± the standard error over the static packings; the paper's ∓1 are the "
        "two-term function it proposes in Sec. 4. Force-consistent E: the Airy field's net x "
        "force 2π tanh(ρ0/2)(E + G) equals the contact force, so E alone (G = 0, as in the "
        "two-term function) is −L/(2π tanh(ρ0/2)), −1/(2 tanh(ρ0/2)) = −0.866 in units of "
        "L/(πd) at Δ = 20 d, D = 10 d. B1 rests on the mean of σϑϑ; its value with σϑϑ read "
        "on the ring at twice the offset is that estimate's systematic spread. \"Next\" is the "
        "largest |x_i| besides E and B1. Force balance: the integral ∮(σρρ e_ρ + σρϑ e_ϑ) ds "
        "of the series fed to the fit and the Airy net force, each against the summed contact "
        "force, for the upper, the lower and the mean fit (the fit stage refuses beyond 1% and "
        "2%). λ: the least-squares amplitude with model × λ ≈ simulation for σxx, σxy, σyy, "
        "per packing (mean ± standard error), over the square |x|, |y| ≤ `region_half_size` "
        "around the pair without a band `surface_band` at the surfaces, split at x = 0 into "
        "front (x > 0) and rear (x < 0); λ > 1: the model underestimates the simulation. The "
        "two-term verdict reads the front σxy, the component of the paper's Fig. 8.");
    const std::vector<const Task*> tasks = experiment("stress_fields", "fit");
    const Task* t = tasks.empty() ? nullptr : tasks.front();
    const Task* st = t ? t->inputs.at("stress") : nullptr;
    const io::ArtifactData* a = t ? load(t) : nullptr;
    const io::ArtifactData* s = st ? load(st) : nullptr;
    const std::string force_consistent = "force balance: −π/(2π√((Δ−D)/(Δ+D)))";
    ReportRow& scene = add("stress.static", "static stress scene",
                           "F_drag < F_Y: intruders at rest (Sec. 3.2)", kNoValue, n);
    ReportRow& e = add("fit.E", "E/(F_drag/πd)", "−1 (Sec. 4; dominant, Fig. 6)", -1.0, n);
    ReportRow& el = add("fit.E_load", "E/(L/πd), L the intruder's own x load",
                        force_consistent + " (not in the paper)", kNoValue, n);
    ReportRow& b = add("fit.B1", "B1/(F_drag/πd)", "+1 (Sec. 4; dominant, Fig. 6)", 1.0, n);
    ReportRow& dom = add("fit.dominant", "E and B1 dominate the spectrum",
                         "only x1 = E and x21 = B1 large (Fig. 6)", kNoValue, n);
    ReportRow& bal =
        add("fit.force_balance", "surface stresses and the Airy field balance the contact force",
            "— (not in the paper)", kNoValue, n);
    ReportRow& full =
        add("fit.lambda_fit",
            "fitted Airy field against the simulation (amplitude λ, model × λ ≈ simulation)",
            "\"well reproduced\" (Sec. 3.2, Fig. 7; no number)", kNoValue, n);
    ReportRow& two =
        add("fit.lambda_two_term", "two-term function against the simulation (λ)",
            "zeroth order; magnitude underestimated (Sec. 4, Fig. 8, σxy)", kNoValue, n);
    const int ln = note(kLiftNote);
    ReportRow& lift = add("lift.stuck", "lift sign, pair below yield (stress_fields)",
                          "attractive (Sec. 4, Fig. 9)", kNoValue, ln);
    const std::string missing =
        t ? not_computed() : "not computed (no stress_fields in the config)";
    if (s) {
      scene.cost = compute_cost({st}, store_);
      static_scene_row(scene, *s);
    } else {
      scene.verdict = missing;
    }
    ReportRow* rows[] = {&e, &el, &b, &dom, &bal, &full, &two, &lift};
    if (!a) {
      for (ReportRow* r : rows) r->verdict = missing;
      return;
    }
    const ComputeCost cost = compute_cost({t}, store_);
    for (ReportRow* r : rows) r->cost = cost;

    // E and B1: the mean fit against the paper, the two intruders beside it.
    auto coefficient = [&](ReportRow& r, const std::string& name, double paper, int digits,
                           const std::string& extra) {
      const std::vector<double>& v = a->f64("mean/" + name);
      r.ours_value = v[0];
      r.ours_lo = v[0] - 2.0 * v[1];
      r.ours_hi = v[0] + 2.0 * v[1];
      r.ours = plus_minus(v[0], v[1], 3) + " (upper " + pair_text(*a, "upper/" + name, digits) +
               ", lower " + pair_text(*a, "lower/" + name, digits) + extra + ")";
      r.verdict = numeric_verdict(r.ours_value, r.ours_lo, r.ours_hi, paper, 0.0);
    };
    coefficient(e, "E_over_F_pi", e.paper_value, 2, "");
    const double E_consistent = a->scalar("E_consistent_over_load_pi");
    el.paper = force_consistent + " = " + paper_minus(sig(E_consistent, 3)) + " (not in the paper)";
    el.paper_value = E_consistent;
    std::string shares;
    if (s && s->has("forces/load_share") && s->has("forces/load_share_err")) {
      const std::vector<double>& share = s->f64("forces/load_share");
      const std::vector<double>& share_err = s->f64("forces/load_share_err");
      shares = "; x load shares lower " + plus_minus(share[0], share_err[0], 2) + ", upper " +
               plus_minus(share[1], share_err[1], 2);
    }
    coefficient(el, "E_over_load_pi", E_consistent, 3, shares);
    coefficient(b, "B1_over_F_pi", b.paper_value, 2,
                "; σϑϑ at twice the ring offset: " + sig(a->scalar("mean/B1_over_F_pi_far"), 3));

    // The spectrum.
    const double unit = t->config.real("drag.force") / std::numbers::pi;
    const std::vector<double>& X = a->f64("X");
    const std::vector<double>& X_err = a->f64("X_err");
    const int iE = analysis::airy_index::E, iB1 = analysis::airy_index::B(1);
    int next = -1;
    for (int i = 0; i < static_cast<int>(X.size()); ++i) {
      if (i == iE || i == iB1) continue;
      if (next < 0 || std::fabs(X[i]) > std::fabs(X[next])) next = i;
    }
    const double small = std::min(std::fabs(X[iE]), std::fabs(X[iB1]));
    const double ratio = small / std::fabs(X[next]);
    const bool beyond_errors =
        small - 2.0 * std::max(X_err[iE], X_err[iB1]) > std::fabs(X[next]) + 2.0 * X_err[next];
    dom.ours = std::string("next: ") + analysis::airy_index::name(next) + " = " +
               plus_minus(X[next] / unit, X_err[next] / unit, 2) + "; min(|E|, |B1|) / |" +
               analysis::airy_index::name(next) + "| = " + sig(ratio, 3);
    dom.ours_value = ratio;
    dom.verdict =
        ratio > 1.0 ? (beyond_errors ? "agrees" : "agrees (not beyond 2σ)")
                    : "differs: " + std::string(analysis::airy_index::name(next)) + " is as large";

    // Force balances of the upper, lower and mean fits.
    double surface_rel = 0.0, airy_rel = 0.0;
    for (const char* g : {"upper/", "lower/", "mean/"}) {
      const std::vector<double>& direct = a->f64(std::string(g) + "force/direct");
      const std::vector<double>& surface = a->f64(std::string(g) + "force/surface");
      const std::vector<double>& airy = a->f64(std::string(g) + "force/airy");
      const double mag = std::hypot(direct[0], direct[1]);
      surface_rel =
          std::max(surface_rel, std::hypot(surface[0] - direct[0], surface[1] - direct[1]) / mag);
      airy_rel = std::max(airy_rel, std::hypot(airy[0] - direct[0], airy[1] - direct[1]) / mag);
    }
    bal.ours = "surface integral within " + sig(100.0 * surface_rel, 2) +
               "% of the contact force, Airy net force (2π tanh(ρ0/2)(E + G), −2πF) within " +
               sig(100.0 * airy_rel, 2) + "% (upper, lower, mean)";
    bal.ours_value = std::max(surface_rel, airy_rel);
    bal.verdict = surface_rel <= 0.01 && airy_rel <= 0.02 ? "agrees (≤ 1% and ≤ 2%)"
                                                          : "differs (beyond 1% or 2%)";

    // The amplitudes lambda, [model][side][component].
    const std::vector<double>& lam = a->f64("lambda/value");
    const std::vector<double>& lam_err = a->f64("lambda/err");
    auto at = [](int model, int side, int c) { return (model * 2 + side) * 3 + c; };
    const std::string region = " (|x|, |y| ≤ " + sig(a->scalar("region_half_size")) +
                               "d, without " + sig(a->scalar("surface_band")) +
                               "d at the surfaces)";
    auto listing = [&](int model) {
      std::vector<std::string> sides;
      for (int side = 0; side < 2; ++side) {
        std::vector<std::string> parts;
        for (int c = 0; c < 3; ++c)
          parts.push_back(std::string(c == 0   ? "σxx "
                                      : c == 1 ? "σxy "
                                               : "σyy ") +
                          plus_minus(lam[at(model, side, c)], lam_err[at(model, side, c)], 3));
        sides.push_back((side == 0 ? "front λ " : "rear ") + join(parts, ", "));
      }
      return join(sides, "; ") + region;
    };
    full.ours = listing(0);
    full.verdict = "— (no number in the paper)";
    two.ours = listing(1);
    const double lxy = lam[at(1, 0, 1)], lxy_err = lam_err[at(1, 0, 1)];
    two.ours_value = lxy;
    two.ours_lo = lxy - 2.0 * lxy_err;
    two.ours_hi = lxy + 2.0 * lxy_err;
    const std::string lxy_text = plus_minus(lxy, lxy_err, 3);
    two.verdict = two.ours_lo > 1.0 ? "agrees (underestimates: λ = " + lxy_text + ")"
                  : two.ours_hi < 1.0
                      ? "differs: the two-term field overestimates (front σxy λ = " + lxy_text + ")"
                      : "not resolved (λ within 2σ of 1)";

    // The lift below yield.
    const std::vector<double>& direct = a->f64("lift/direct");
    const std::vector<double>& seeds = a->f64("lift/direct_seed");
    const std::vector<double>& surface = a->f64("lift/surface");
    const std::size_t n_seeds = seeds.size() / 2;
    std::vector<std::string> sides;
    int attractive = 0, repulsive = 0;
    for (std::size_t j = 0; j < 2 && j < direct.size(); ++j) {
      double var = 0.0;
      for (std::size_t k = 0; k < n_seeds; ++k)
        var += (seeds[k * 2 + j] - direct[j]) * (seeds[k * 2 + j] - direct[j]);
      const double se = n_seeds > 1 ? std::sqrt(var / double(n_seeds - 1) / double(n_seeds)) : 0.0;
      sides.push_back(std::string(j == 0 ? "lower " : "upper ") + signed_sig(direct[j], 2) +
                      (se > 0 ? " ± " + sig(se, 1) : ""));
      if (se > 0 && direct[j] > 2.0 * se) ++attractive;
      if (se > 0 && direct[j] < -2.0 * se) ++repulsive;
    }
    lift.ours = join(sides, ", ") + " k_n d (" + std::to_string(n_seeds) + " seeds)";
    if (surface.size() >= 2)
      lift.ours += "; surface integral: lower " + signed_sig(surface[0], 2) + ", upper " +
                   signed_sig(surface[1], 2);
    lift.verdict = repulsive > 0     ? "differs: repulsive beyond 2σ"
                   : attractive == 2 ? "agrees"
                                     : "not resolved (|lift| < 2σ)";
  }

  const io::Config& config_;
  ArtifactStore& store_;
  TaskGraph graph_;
  Report report_;
  std::deque<ReportRow> rows_;
  std::map<std::string, std::optional<io::ArtifactData>> loaded_;
};

}  // namespace

std::string profile_of(const std::string& config_path) {
  const std::string file = std::filesystem::path(config_path).filename().string();
  if (file == "paper.yaml") return "full";
  if (file == "quick.yaml") return "quick";
  if (file == "ci.yaml") return "ci";
  return "";
}

Report make_report(const io::Config& config, const std::string& config_path, ArtifactStore& store) {
  return ReportBuilder(config, config_path, store).build();
}

}  // namespace granudrag::pipeline
