// Stage `yield`: the yield force F_Y by bracketing and bisection on F_drag
// (analysis/yield.h). Every probe is an ordinary cached `steady` task at
// drag.force = F, so a rerun replays the search from the cache and an
// interrupted search resumes where it stopped.
//
// Definition: a probe "does not move" when its steady state is stuck, i.e.
// the intruders came to rest: they travelled less than
// steady.stuck_displacement (0.01 d) over steady.stuck_window (500 t0) -- the
// stop rule of the drag run -- or over the whole production window. A probe
// creeping slower than the old 1 d / 500 t0 rule could see is run on until it
// arrests or its time is up, not guessed; F_Y is the midpoint of the final bracket
// [largest stuck F, smallest moving F], whose width is at most
// yield.relative_width of F_Y. A probe that ends on drag.max_time while
// still creeping counts as moving; the artifact lists each probe's state and
// stop reason, and counts such probes, so they are visible. Below
// yield.time_reference_mu_b the probes run longer by reference/mu_b (the
// arrest time grows like 1/mu_b). The first probe is yield.initial_guess
// mu_b m g (m: the small-disk mass); the bracket expands by factors of two
// on either side until it holds a sign change.
#include "analysis/yield.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "pipeline/stages/stages.h"

namespace granudrag::pipeline::stages {

namespace {

class YieldStage final : public SearchStage {
 public:
  std::string name() const override { return "yield"; }
  int version() const override { return 4; }
  std::string description() const override {
    return "yield force F_Y by bisection on F_drag, each probe a cached steady task";
  }
  std::string probe_stage() const override { return "steady"; }
  // The base chain: a change upstream of the drag runs changes this key.
  std::vector<std::string> upstream() const override { return {"equilibrate"}; }
  std::vector<std::string> keys() const override {
    // Everything the probes read except the force they vary.
    std::set<std::string> k;
    for (const Stage* s : {&drag_stage(), &steady_stage()})
      for (const auto& key : s->keys()) k.insert(key);
    k.erase("drag.force");
    for (const char* y : {"yield.initial_guess", "yield.relative_width", "yield.max_probes",
                          "yield.time_reference_mu_b", "bottom.mu_b", "bottom.g"})
      k.insert(y);
    return {k.begin(), k.end()};
  }

  analysis::YieldSearchOptions options(const StageContext& ctx) const {
    analysis::YieldSearchOptions o;
    const double mu_b_m_g = ctx.real("bottom.mu_b") * 1.0 * ctx.real("bottom.g");
    o.initial_force = mu_b_m_g > 0 ? ctx.real("yield.initial_guess") * mu_b_m_g : 1e-3;
    o.relative_width = ctx.real("yield.relative_width");
    o.max_probes = static_cast<std::size_t>(ctx.integer("yield.max_probes"));
    return o;
  }

  // Near F_Y the pair decelerates on the time scale of the bottom friction,
  // ~1/mu_b: the latest arrests came ~3800 t0 after the start at mu_b = 0.2
  // (Delta = 15d; 6700 t0 at Delta = 20d). Below yield.time_reference_mu_b
  // the probes' drag.min_time and drag.max_time are stretched by
  // reference/mu_b so that the stuck/moving verdict has the same margin.
  static double time_scale(const StageContext& ctx) {
    const double ref = ctx.real("yield.time_reference_mu_b"), mu_b = ctx.real("bottom.mu_b");
    return ref > 0.0 && mu_b > 0.0 ? std::max(1.0, ref / mu_b) : 1.0;
  }

  static std::vector<analysis::YieldProbe> probes_of(const StageContext& ctx) {
    std::vector<analysis::YieldProbe> out;
    for (const auto& p : ctx.probes())
      out.push_back(
          {std::get<double>(p.overrides.at("drag.force")), p.data->attribute("state") != "stuck"});
    return out;
  }

  std::optional<std::map<std::string, io::Value>> next_probe(
      const StageContext& ctx) const override {
    auto probes = probes_of(ctx);
    analysis::YieldStep step = analysis::next_yield_probe(probes, options(ctx));
    ctx.progress().update(static_cast<double>(probes.size()),
                          static_cast<double>(options(ctx).max_probes), "probes");
    if (step.status != analysis::YieldStatus::Probe) return std::nullopt;
    std::map<std::string, io::Value> next{{"drag.force", step.next_force}};
    if (const double s = time_scale(ctx); s > 1.0) {
      next["drag.min_time"] = ctx.real("drag.min_time") * s;
      next["drag.max_time"] = ctx.real("drag.max_time") * s;
    }
    return next;
  }

  StageResult run(const StageContext& ctx) const override {
    auto probes = probes_of(ctx);
    analysis::YieldResult r = analysis::yield_result(probes, options(ctx));
    const double mu_b_m_g = ctx.real("bottom.mu_b") * ctx.real("bottom.g");
    std::vector<double> force, speed, speed_err;
    std::vector<std::int64_t> moved;
    std::string keys, states, stops;
    // Probes counted as moving that ended on drag.max_time still creeping
    // (decelerating, or V not resolved): a later arrest would move the bracket
    // up. Moving ones (steady or accelerating V) are moving beyond doubt.
    std::int64_t unproven = 0;
    for (const auto& p : ctx.probes()) {
      const std::string st = p.data->attribute("state");
      const std::string stop =
          p.data->has_attribute("stop_reason") ? p.data->attribute("stop_reason") : "";
      states += (states.empty() ? "" : ",") + st;
      stops += (stops.empty() ? "" : ",") + stop;
      if (st == "creeping" && stop == "max_time") ++unproven;
      force.push_back(std::get<double>(p.overrides.at("drag.force")));
      speed.push_back(p.data->scalar("V"));
      speed_err.push_back(p.data->scalar("V_error"));
      moved.push_back(p.data->attribute("state") != "stuck" ? 1 : 0);
      keys += (keys.empty() ? "" : ",") + p.key;
    }
    StageResult out;
    auto& d = out.data;
    d.put("probe_force", force, "k_n d", "F_drag of each probe, in the order run");
    d.put("probe_V", speed, "d/sqrt(m/k_n)", "steady speed of each probe");
    d.put("probe_V_error", speed_err, "d/sqrt(m/k_n)", "its standard error");
    d.put_int("probe_moves", moved, "1", "1 if the probe was not stuck");
    d.set_attribute("probe_keys", keys);
    d.set_attribute("probe_states", states);
    d.set_attribute("probe_stop_reasons", stops);
    d.put_scalar_int("probes_creeping_on_max_time", unproven, "1",
                     "probes counted as moving that ended on drag.max_time still creeping "
                     "(decelerating or V unresolved): a later arrest would move the bracket up");
    d.set_attribute("status", analysis::to_string(r.status));
    d.put_scalar("F_lo", r.f_lo, "k_n d", "largest force at which the intruders were stuck");
    d.put_scalar("F_hi", r.f_hi, "k_n d", "smallest force at which they moved");
    d.put_scalar("F_Y", r.estimate, "k_n d", "yield force, midpoint of the bracket");
    d.put_scalar("F_Y_over_mu_b_m_g", mu_b_m_g > 0 ? r.estimate / mu_b_m_g : std::nan(""), "1",
                 "F_Y / (mu_b m g), m the small-disk mass");
    out.summary = {{"F_Y", r.estimate},       {"F_lo", r.f_lo},
                   {"F_hi", r.f_hi},          {"status", analysis::to_string(r.status)},
                   {"probes", probes.size()}, {"probes_creeping_on_max_time", unproven}};
    if (mu_b_m_g > 0) out.summary["F_Y_over_mu_b_m_g"] = r.estimate / mu_b_m_g;
    return out;
  }
};

}  // namespace

const Stage& yield_stage() {
  static const YieldStage stage;
  return stage;
}

}  // namespace granudrag::pipeline::stages
