// The reproduction report (pipeline/report.h) on artifacts made by hand in a
// temporary cache: each number is read back with its uncertainty, compute
// time is summed over upstream tasks with a shared upstream counted once and
// a search counted through its probes, a missing artifact gives "not
// computed", and the command writes both files and exits like the others.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <functional>
#include <numbers>

#include "pipeline/report.h"
#include "test_support.h"

namespace granudrag::pipeline {
namespace {

using granudrag::testing::TempDir;

class QuietProgress final : public TaskProgress {
 public:
  void update(double, double, const std::string&) override {}
  void note(const std::string&) override {}
};

// Saves `data` as the artifact of `t` with a sidecar recording `wall_s`
// seconds on `threads` threads.
void save(ArtifactStore& store, const Task& t, io::ArtifactData data, double wall_s,
          int threads = 1) {
  Provenance p;
  p.wall_seconds = wall_s;
  p.threads = threads;
  p.host = "test";
  store.save(t.manifest, t.label, std::move(data), p);
}

io::ArtifactData scalar_artifact(double v) {
  io::ArtifactData d;
  d.put_scalar("value", v, "1", "a number");
  return d;
}

// A steady artifact as the steady stage writes it (the fields the report reads).
io::ArtifactData steady_artifact(double force, double v, double v_error, const std::string& state,
                                 std::vector<double> lift = {0.0, 0.0},
                                 std::vector<double> lift_error = {1.0, 1.0}) {
  io::ArtifactData d;
  d.put_scalar("F_drag", force, "k_n d", "drag force");
  d.put_scalar("V", v, "d/sqrt(m/k_n)", "speed");
  d.put_scalar("V_error", v_error, "d/sqrt(m/k_n)", "its error");
  d.put("lift", lift, "k_n d", "lift");
  d.put("lift_error", lift_error, "k_n d", "its error");
  d.set_attribute("state", state);
  return d;
}

const ReportRow& row(const Report& r, const std::string& id) {
  for (const auto& x : r.rows)
    if (x.id == id) return x;
  ADD_FAILURE() << "no row " << id;
  static const ReportRow none;
  return none;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// The task of `stage` in `g` whose configuration satisfies `pick`.
const Task* find_task(const TaskGraph& g, const std::string& stage,
                      const std::function<bool(const io::Config&)>& pick) {
  const Task* found = nullptr;
  for (const auto& t : g.tasks())
    if (t->stage->name() == stage && pick(t->config)) {
      EXPECT_EQ(found, nullptr) << "two " << stage << " tasks match";
      found = t.get();
    }
  EXPECT_NE(found, nullptr) << "no " << stage << " task matches";
  return found;
}

TEST(ReportCost, SharedUpstreamIsCountedOnce) {
  testing::CountingStage a("rep_a", {}, {"scene.phi"});
  testing::CountingStage b("rep_b", {"rep_a"}, {"scene.phi"});
  testing::CountingStage c("rep_c", {"rep_a"}, {"scene.D"});
  TaskGraph g([&](const std::string& n) -> const Stage* {
    return n == "rep_a" ? &a : n == "rep_b" ? &b : n == "rep_c" ? &c : nullptr;
  });
  const io::Config cfg = testing::ci_config();
  const Task& tb = g.add(b, cfg);
  const Task& tc = g.add(c, cfg);
  ASSERT_EQ(g.tasks().size(), 3u);  // rep_a is one task, upstream of both
  TempDir dir;
  ArtifactStore store(dir.path);
  save(store, *tb.inputs.at("rep_a"), scalar_artifact(1), 1.5, 1);
  save(store, tb, scalar_artifact(2), 2.25, 4);
  save(store, tc, scalar_artifact(3), 4.0, 1);

  const ComputeCost both = compute_cost({&tb, &tc}, store);
  EXPECT_DOUBLE_EQ(both.wall_seconds, 1.5 + 2.25 + 4.0);
  EXPECT_EQ(both.tasks, 3);
  EXPECT_EQ(both.threads, (std::set<int>{1, 4}));
  EXPECT_EQ(both.unrecorded, 0);

  const ComputeCost one = compute_cost({&tc}, store);
  EXPECT_DOUBLE_EQ(one.wall_seconds, 1.5 + 4.0);
  EXPECT_EQ(one.tasks, 2);

  // An artifact without its sidecar is counted as unrecorded, not as zero.
  std::filesystem::remove(
      store.path_for("rep_a", tb.inputs.at("rep_a")->key).replace_extension(".run.json"));
  const ComputeCost gap = compute_cost({&tb, &tc}, store);
  EXPECT_DOUBLE_EQ(gap.wall_seconds, 2.25 + 4.0);
  EXPECT_EQ(gap.unrecorded, 1);
}

// The ci profile's graph with a few of its artifacts made by hand.
class ReportOnHandMadeCache : public ::testing::Test {
 protected:
  void SetUp() override {
    graph = TaskGraph::build(config, {});
    size = &graph.add(*find_stage("size"), config);
    // The fig4 search (Delta = 15d, the paper's box); yield_delta adds one at
    // 20d, the extensions' box_yield_* others in other boxes.
    yield = find_task(graph, "yield", [](const io::Config& c) {
      return c.real("scene.Delta") == 15.0 && c.integer("scene.N") == 4000 &&
             c.real("scene.aspect_ratio") == 1.5;
    });
    auto two_intruders_at = [](double phi, double force) {
      return [=](const io::Config& c) {
        return c.integer("scene.N_intruder") == 2 && c.real("scene.Delta") == 20.0 &&
               c.real("scene.phi") == phi && c.real("drag.force") == force;
      };
    };
    two_at_005 = find_task(graph, "steady", two_intruders_at(0.80, 0.05));
    phi_082 = find_task(graph, "steady", two_intruders_at(0.82, 0.05));
    three_at_005 = find_task(graph, "steady", [](const io::Config& c) {
      return c.integer("scene.N_intruder") == 3 && c.real("drag.force") == 0.05;
    });
    ASSERT_TRUE(size && yield && two_at_005 && phi_082 && three_at_005);

    io::ArtifactData s;
    s.put_scalar("L", 62.657769, "d", "");
    s.put_scalar("Lx", 62.0, "d", "");
    s.put_scalar("Ly", 94.98377, "d", "");
    s.put_scalar_int("N_wall", 124, "1", "");
    s.put_scalar_int("N_mobile", 3876, "1", "");
    s.put_scalar_int("n_small", 1938, "1", "");
    s.put_scalar_int("n_large", 1938, "1", "");
    save(store, *size, std::move(s), kSizeWall);
  }

  // The yield search's upstream and its probes, replayed as the runner
  // replays it: stuck below 0.0195, moving above. Returns the compute time
  // the report must find (every distinct task once, the search itself not).
  double make_yield_search() {
    const Task* eq = yield->inputs.at("equilibrate");
    const Task* pack = eq->inputs.at("pack");
    EXPECT_EQ(eq->inputs.at("size"), size);  // shared with the size rows
    save(store, *pack, scalar_artifact(0), kPackWall);
    save(store, *eq, scalar_artifact(0), kEquilibrateWall);
    double expected = kSizeWall + kPackWall + kEquilibrateWall;

    const auto& search = dynamic_cast<const SearchStage&>(*yield->stage);
    io::ArtifactData eq_data = scalar_artifact(0);
    QuietProgress progress;
    StageContext ctx(search, yield->config, {{"equilibrate", &eq_data}}, progress, 1);
    TaskGraph probes;
    std::deque<io::ArtifactData> data;
    std::vector<Probe> done;
    std::vector<double> forces;
    double drag_wall = 8.0;
    while (auto next = search.next_probe(ctx)) {
      const double f = std::get<double>(next->at("drag.force"));
      const Task& steady = probes.add(*find_stage("steady"), yield->config.with(*next, "probe"));
      const Task* drag = steady.inputs.at("drag");
      EXPECT_EQ(drag->inputs.at("equilibrate")->key, eq->key);  // shared upstream
      save(store, *drag, scalar_artifact(f), drag_wall);
      data.push_back(
          steady_artifact(f, f < 0.0195 ? 0.0 : 0.005, 0.0001, f < 0.0195 ? "stuck" : "moving"));
      save(store, steady, data.back(), 0.125);
      expected += drag_wall + 0.125;
      drag_wall *= 2;
      forces.push_back(f);
      done.push_back(Probe{*next, steady.key, &data.back()});
      ctx.set_probes(done);
    }
    EXPECT_GE(forces.size(), 2u);

    io::ArtifactData y;
    y.put("probe_force", forces, "k_n d", "");
    y.put_scalar_int("probes_creeping_on_max_time", 0, "1", "");
    y.set_attribute("status", "done");
    y.put_scalar("F_lo", 0.019, "k_n d", "");
    y.put_scalar("F_hi", 0.021, "k_n d", "");
    y.put_scalar("F_Y", 0.020, "k_n d", "");
    y.put_scalar("F_Y_over_mu_b_m_g", 1000.0, "1", "");
    // The search's own time includes its probes': never added.
    save(store, *yield, std::move(y), 1.0e6);
    return expected;
  }

  static constexpr double kSizeWall = 0.5, kPackWall = 1.0, kEquilibrateWall = 2.0;
  io::Config config = testing::ci_config();
  TempDir dir;
  ArtifactStore store{dir.path};
  TaskGraph graph;
  const Task *size = nullptr, *yield = nullptr, *two_at_005 = nullptr, *phi_082 = nullptr,
             *three_at_005 = nullptr;
};

TEST_F(ReportOnHandMadeCache, SizeRowsReadTheSizeArtifact) {
  const Report r = make_report(config, "configs/ci.yaml", store);
  EXPECT_EQ(r.profile, "ci");
  EXPECT_DOUBLE_EQ(row(r, "size.L").ours_value, 62.657769);
  EXPECT_EQ(row(r, "size.L").verdict, "agrees");
  EXPECT_EQ(row(r, "size.Lx").verdict, "agrees");
  EXPECT_TRUE(contains(row(r, "size.Ly").verdict, "differs by +0.025%"))
      << row(r, "size.Ly").verdict;
  EXPECT_EQ(row(r, "size.N_wall").verdict, "agrees");
  EXPECT_EQ(row(r, "size.N_mobile").ours, "3876 (1938 small + 1938 large)");
  EXPECT_DOUBLE_EQ(row(r, "size.L").cost.wall_seconds, kSizeWall);
  EXPECT_EQ(row(r, "size.L").cost.tasks, 1);
}

TEST_F(ReportOnHandMadeCache, YieldForceWithItsBracketAndItsProbesCost) {
  const double expected_wall = make_yield_search();
  const Report r = make_report(config, "configs/ci.yaml", store);
  const ReportRow& fy = row(r, "yield.F_Y");
  EXPECT_DOUBLE_EQ(fy.ours_value, 0.020);
  EXPECT_DOUBLE_EQ(fy.ours_lo, 0.019);
  EXPECT_DOUBLE_EQ(fy.ours_hi, 0.021);
  EXPECT_TRUE(contains(fy.ours, "0.02 [0.019, 0.021]")) << fy.ours;
  // 1.8e-2 (+-0.05e-2 for its printed digits) lies below the bracket.
  EXPECT_EQ(fy.verdict, "differs by +11%");
  EXPECT_DOUBLE_EQ(fy.cost.wall_seconds, expected_wall);

  const ReportRow& ratio = row(r, "yield.ratio[mu_b=0.2]");
  EXPECT_NEAR(ratio.ours_value, 1000.0, 1e-9);
  EXPECT_NEAR(ratio.ours_lo, 950.0, 1e-9);
  EXPECT_NEAR(ratio.ours_hi, 1050.0, 1e-9);
  EXPECT_EQ(ratio.verdict, "differs by +8.7%");
  EXPECT_TRUE(contains(row(r, "yield.ratio_constant").verdict, "fewer than two μ_b"));
  EXPECT_TRUE(contains(row(r, "yield.delta_independent").verdict, "not computed"));

  // The CSV carries the same numbers.
  const std::string csv = report_csv(r);
  EXPECT_TRUE(contains(csv, ",0.02,0.019,0.021,differs by +11%,")) << csv;
}

TEST_F(ReportOnHandMadeCache, MissingArtifactsAreNotComputed) {
  const Report r = make_report(config, "configs/ci.yaml", store);
  for (const char* id :
       {"yield.F_Y", "stress.static", "fit.E", "fit.E_load", "fit.B1", "fit.dominant",
        "fit.force_balance", "fit.lambda_fit", "fit.lambda_two_term", "lift.stuck",
        "fv.three_vs_two", "fv.order_phi", "fv.converged"})
    EXPECT_EQ(row(r, id).verdict.rfind("not computed", 0), 0u) << id << ": " << row(r, id).verdict;
  EXPECT_EQ(row(r, "fit.E").verdict, "not computed (run make paper PROFILE=ci)");
  EXPECT_EQ(row(r, "fit.E").cost.tasks, 0);
  // ci's fig2_delta has one Delta: the ordering cannot be computed from it.
  EXPECT_EQ(row(r, "fv.order_delta").verdict,
            "not computed (fewer than two Δ cached at one force; "
            "run make paper PROFILE=ci)");
  // Another config names the command instead of a profile.
  const Report other = make_report(config, "/tmp/mine.yaml", store);
  EXPECT_EQ(row(other, "fit.E").verdict, "not computed (run granudrag run /tmp/mine.yaml)");
}

// The stress_fields rows: the static seeds from the stress artifact, E and B1
// of the mean fit with both intruders beside it, the force balances, the
// amplitudes lambda and the lift, each number with its error.
TEST_F(ReportOnHandMadeCache, StressFieldRowsReadTheFitAndItsStressUpstream) {
  const Task* fit = find_task(graph, "fit", [](const io::Config&) { return true; });
  ASSERT_NE(fit, nullptr);
  const Task* stress = fit->inputs.at("stress");
  io::ArtifactData s;
  s.put_scalar_int("seeds", 1, "1", "");
  s.put_scalar_int("seeds_requested", 2, "1", "");
  s.put_int("seed/static", {1, 0}, "1", "");
  s.put("seed/intruder_drift", {0.01, 0.3}, "d", "");
  s.put("seed/settle_time", {10.0, 40.0}, "sqrt(m/k_n)", "");
  s.put_scalar("window", 20.0, "sqrt(m/k_n)", "");
  s.put_scalar("drift_tolerance", 0.05, "d", "");
  s.put("forces/load_share", {0.55, 0.45}, "1", "");
  s.put("forces/load_share_err", {0.02, 0.02}, "1", "");
  save(store, *stress, std::move(s), 4.0);

  const double unit = fit->config.real("drag.force") / std::numbers::pi;
  io::ArtifactData a;
  const struct {
    const char* g;
    double E, B1, fx;
  } groups[] = {
      {"upper/", -0.8, 0.7, -0.009}, {"lower/", -1.0, 0.9, -0.011}, {"mean/", -0.9, 0.8, -0.010}};
  for (const auto& q : groups) {
    const std::string g = q.g;
    a.put(g + "E_over_F_pi", {q.E, g == "mean/" ? 0.02 : 0.05}, "1", "");
    a.put(g + "B1_over_F_pi", {q.B1, 0.05}, "1", "");
    a.put(g + "E_over_load_pi", {g == "mean/" ? -0.87 : q.E, 0.005}, "1", "");
    a.put_scalar(g + "B1_over_F_pi_far", q.B1 + 0.01, "1", "");
    a.put(g + "force/direct", {q.fx, 0.001}, "k_n d", "");
    // The lower fit's surface integral is 2% off in x.
    a.put(g + "force/surface", {q.g == std::string("lower/") ? 1.02 * q.fx : q.fx, 0.001}, "k_n d",
          "");
    a.put(g + "force/airy", {1.001 * q.fx, 0.001}, "k_n d", "");
  }
  a.put_scalar("E_consistent_over_load_pi", -0.8660254037844388, "1", "");
  std::vector<double> X(35, 1e-4 * unit), X_err(35, 1e-5 * unit);
  X[0] = -0.9 * unit;   // E
  X[20] = 0.8 * unit;   // B1
  X[34] = -0.1 * unit;  // B'8
  a.put("X", X, "k_n d", "");
  a.put("X_err", X_err, "k_n d", "");
  std::vector<double> lam(12, 0.5), lam_err(12, 0.01);
  lam[(1 * 2 + 0) * 3 + 1] = 1.3;  // two-term, front, xy
  lam_err[(1 * 2 + 0) * 3 + 1] = 0.05;
  a.put("lambda/value", lam, "1", "");
  a.put("lambda/err", lam_err, "1", "");
  a.put("lift/direct", {0.003, 0.0025}, "k_n d", "");
  a.put("lift/direct_seed", {0.002, 0.0015, 0.004, 0.0035}, "k_n d", "");
  a.put("lift/surface", {0.0031, 0.0021}, "k_n d", "");
  a.put_scalar("region_half_size", 25.0, "d", "");
  a.put_scalar("surface_band", 2.0, "d", "");
  save(store, *fit, std::move(a), 1.0);
  const Report r = make_report(config, "configs/ci.yaml", store);

  const ReportRow& st = row(r, "stress.static");
  EXPECT_EQ(st.ours,
            "1 of 2 seeds at rest: drift ≤ 0.01 d over the 20 t0 window (tolerance 0.05 d), "
            "after 10 t0 of settling; creeping (drift over the last window): 0.3 d");
  EXPECT_EQ(st.verdict, "differs: 1 of 2 seeds creeping (left out)");
  EXPECT_GE(st.cost.tasks, 1);

  const ReportRow& e = row(r, "fit.E");
  EXPECT_EQ(e.ours, "-0.9 ± 0.02 (upper -0.8 ± 0.05, lower -1 ± 0.05)");
  EXPECT_NEAR(e.ours_lo, -0.94, 1e-12);
  EXPECT_EQ(e.verdict, "differs by -10%");
  const ReportRow& el = row(r, "fit.E_load");
  EXPECT_TRUE(contains(el.paper, "= −0.866 (not in the paper)")) << el.paper;
  EXPECT_TRUE(contains(el.ours,
                       "-0.87 ± 0.005 (upper -0.8 ± 0.005, lower -1 ± 0.005; x load "
                       "shares lower 0.55 ± 0.02, upper 0.45 ± 0.02)"))
      << el.ours;
  EXPECT_EQ(el.verdict, "agrees");
  const ReportRow& b = row(r, "fit.B1");
  EXPECT_TRUE(contains(b.ours,
                       "0.8 ± 0.05 (upper 0.7 ± 0.05, lower 0.9 ± 0.05; σϑϑ at twice "
                       "the ring offset: 0.81)"))
      << b.ours;
  EXPECT_EQ(b.verdict, "differs by -20%");
  EXPECT_TRUE(contains(row(r, "fit.dominant").ours, "next: B'8 = -0.1"))
      << row(r, "fit.dominant").ours;

  const ReportRow& bal = row(r, "fit.force_balance");
  EXPECT_TRUE(contains(bal.ours, "surface integral within 2% of the contact force")) << bal.ours;
  EXPECT_TRUE(contains(bal.ours, "within 0.1% (upper, lower, mean)")) << bal.ours;
  EXPECT_TRUE(contains(bal.verdict, "differs")) << bal.verdict;

  const ReportRow& full = row(r, "fit.lambda_fit");
  EXPECT_EQ(full.ours,
            "front λ σxx 0.5 ± 0.01, σxy 0.5 ± 0.01, σyy 0.5 ± 0.01; rear σxx 0.5 ± 0.01, σxy "
            "0.5 ± 0.01, σyy 0.5 ± 0.01 (|x|, |y| ≤ 25d, without 2d at the surfaces)");
  EXPECT_EQ(full.verdict, "— (no number in the paper)");
  const ReportRow& two = row(r, "fit.lambda_two_term");
  EXPECT_TRUE(contains(two.ours, "front λ σxx 0.5 ± 0.01, σxy 1.3 ± 0.05,")) << two.ours;
  EXPECT_EQ(two.verdict, "agrees (underestimates: λ = 1.3 ± 0.05)");
  EXPECT_DOUBLE_EQ(two.ours_value, 1.3);

  const ReportRow& lift = row(r, "lift.stuck");
  EXPECT_TRUE(contains(lift.ours, "lower +0.003 ± 0.001, upper +0.0025 ± 0.001 k_n d (2 seeds)"))
      << lift.ours;
  EXPECT_TRUE(contains(lift.ours, "; surface integral: lower +0.0031, upper +0.0021")) << lift.ours;
  EXPECT_EQ(lift.verdict, "agrees");
}

TEST_F(ReportOnHandMadeCache, SpeedOrderingsUseTheMeansAndTheirErrors) {
  save(store, *two_at_005,
       steady_artifact(0.05, 0.030, 0.001, "moving", {3e-3, -1e-4}, {1e-3, 1e-3}), 3.0);
  save(store, *three_at_005, steady_artifact(0.05, 0.036, 0.001, "moving"), 5.0);
  save(store, *phi_082, steady_artifact(0.05, 0.020, 0.001, "moving"), 7.0);
  const Report r = make_report(config, "configs/ci.yaml", store);

  const ReportRow& three = row(r, "fv.three_vs_two");
  EXPECT_TRUE(contains(three.ours, "V3 − V2 = +0.006 ± 0.001 (F = 0.05)")) << three.ours;
  EXPECT_EQ(three.verdict, "agrees (three faster beyond 2σ at 1 of 1 forces)");
  // Both runs and their one shared upstream with a sidecar (the size task).
  EXPECT_DOUBLE_EQ(three.cost.wall_seconds, 3.0 + 5.0 + kSizeWall);
  EXPECT_EQ(three.cost.tasks, 3);

  const ReportRow& phi = row(r, "fv.order_phi");
  EXPECT_TRUE(contains(phi.ours, "φ = 0.8, 0.82: holds at F = 0.05")) << phi.ours;
  EXPECT_EQ(phi.verdict, "agrees (beyond 2σ at 1 of 1 forces)");

  // Lift: one intruder beyond 2 se attractive, the other within errors.
  const ReportRow& lift = row(r, "lift.moving");
  EXPECT_TRUE(contains(lift.ours, "1 attractive (F = 0.05), 0 repulsive")) << lift.ours;
  EXPECT_EQ(lift.verdict, "agrees");

  // None of the three moving points carries the steady flag.
  const ReportRow& conv = row(r, "fv.converged");
  EXPECT_TRUE(contains(conv.ours, "0 of 3 (0%)")) << conv.ours;
  EXPECT_EQ(conv.verdict, "differs: 3 moving points without a steady V");

  // A reversal within errors is not a verdict either way.
  save(store, *three_at_005, steady_artifact(0.05, 0.029, 0.001, "moving"), 5.0);
  const Report again = make_report(config, "configs/ci.yaml", store);
  EXPECT_EQ(row(again, "fv.three_vs_two").verdict, "not resolved (within 2σ at every force)");
  io::ArtifactData flagged = steady_artifact(0.05, 0.029, 0.001, "moving");
  flagged.set_attribute("quality", "steady");
  save(store, *three_at_005, flagged, 5.0);
  const Report third = make_report(config, "configs/ci.yaml", store);
  const ReportRow& one = row(third, "fv.converged");
  EXPECT_TRUE(contains(one.ours, "1 of 3 (33%)")) << one.ours;
  EXPECT_TRUE(contains(one.ours, "three: 1/1")) << one.ours;

  const std::string md = report_markdown(r);
  EXPECT_TRUE(contains(md, "| quantity | paper | ours | verdict | compute |")) << md;
  EXPECT_TRUE(contains(md, "| three vs two intruders at fixed F (Fig. A.1) [")) << md;
  EXPECT_TRUE(contains(md, "8.5 s, 3 tasks, 1 thread |")) << md;
}

TEST(Report, RestitutionIsComputedOnTheSpot) {
  TempDir dir;
  ArtifactStore store(dir.path);
  const Report r = make_report(testing::ci_config(), "configs/ci.yaml", store);
  const ReportRow& e = row(r, "contact.e_n");
  EXPECT_TRUE(e.cost.on_the_spot);
  EXPECT_EQ(e.verdict, "agrees");
  // exp(-pi) = 0.0432; at dt = t_c/50 the onset-phase mean is within ~1%.
  EXPECT_NEAR(e.ours_value, std::exp(-std::numbers::pi), 0.015 * std::exp(-std::numbers::pi));
  EXPECT_LT(e.ours_lo, e.ours_value);
  EXPECT_GT(e.ours_hi, e.ours_value);
  EXPECT_TRUE(contains(e.ours, "computed on the spot")) << e.ours;
}

// The command as a user runs it.
struct Result {
  int code;
  std::string output;
};

Result granudrag(const std::string& args) {
  std::string cmd = std::string(GRANUDRAG_BINARY_DIR) + "/granudrag " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(ReportCli, WritesBothFilesFromAnEmptyCache) {
  TempDir dir;
  const std::string ci = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";
  const Result r = granudrag("report " + ci + " --cache " + (dir.path / "cache").string() +
                             " --out " + (dir.path / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string md = testing::slurp(dir.path / "out" / "reproduction.md");
  const std::string csv = testing::slurp(dir.path / "out" / "reproduction.csv");
  EXPECT_TRUE(contains(md, "not computed (run make paper PROFILE=ci)")) << md;
  EXPECT_TRUE(contains(md, "computed on the spot")) << md;
  EXPECT_EQ(csv.rfind("id,quantity,paper,paper_value,ours,", 0), 0u) << csv;
  // One CSV line per table row.
  std::size_t table_rows = 0, csv_lines = 0;
  for (std::size_t i = md.find("\n| "); i != std::string::npos; i = md.find("\n| ", i + 1))
    ++table_rows;
  for (char c : csv) csv_lines += c == '\n';
  EXPECT_EQ(csv_lines, table_rows);                                    // each with its header
  EXPECT_FALSE(std::filesystem::exists(dir.path / "cache" / "size"));  // nothing computed
}

// One number on stdout (make number-<id>); an unknown id lists the ids.
TEST(ReportCli, OnlyPrintsOneNumberOrListsTheIds) {
  TempDir dir;
  const std::string ci = std::string(GRANUDRAG_SOURCE_DIR) + "/configs/ci.yaml";
  const std::string cache = " --cache " + (dir.path / "cache").string();
  const Result one = granudrag("report " + ci + cache + " --only contact.e_n");
  ASSERT_EQ(one.code, 0) << one.output;
  EXPECT_EQ(one.output.rfind("contact.e_n: e_n, small", 0), 0u) << one.output;
  EXPECT_TRUE(contains(one.output, "ours:    0.0427")) << one.output;
  EXPECT_FALSE(contains(one.output, "size.L")) << one.output;
  const Result family = granudrag("report " + ci + cache + " --only size.");
  EXPECT_EQ(family.code, 0);
  EXPECT_TRUE(contains(family.output, "size.Lx:") && contains(family.output, "size.N_wall:"))
      << family.output;
  const Result none = granudrag("report " + ci + cache + " --only nope");
  EXPECT_EQ(none.code, 2);
  EXPECT_TRUE(contains(none.output, "no number matches 'nope'") &&
              contains(none.output, " yield.F_Y "))
      << none.output;
}

TEST(ReportCli, UsageAndConfigErrorsExitTwo) {
  TempDir dir;
  EXPECT_EQ(granudrag("report").code, 2);
  EXPECT_EQ(granudrag("report " + (dir.path / "missing.yaml").string()).code, 2);
  const std::string bad = (dir.path / "bad.yaml").string();
  std::ofstream(bad) << "extends: " << GRANUDRAG_SOURCE_DIR << "/configs/paper.yaml\n"
                     << "scene:\n  phi: 0.95\n";
  const Result r = granudrag("report " + bad + " --out " + (dir.path / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path / "out" / "reproduction.md"));
}

// The ci profile with yield_seeds over three packings at mu_b = 0.2,
// Delta = 15d, and `more` experiments after it.
std::string seeds_config(const std::string& more = "") {
  return std::string("extends: ") + GRANUDRAG_SOURCE_DIR +
         "/configs/ci.yaml\n"
         "experiments:\n"
         "  yield_seeds:\n"
         "    target: yield\n"
         "    fixed:\n"
         "      scene:\n"
         "        Delta: 15.0\n"
         "      drag:\n"
         "        min_time: 1000.0\n"
         "        max_time: 4000.0\n"
         "      yield:\n"
         "        relative_width: 0.5\n"
         "        max_probes: 4\n"
         "    grid:\n"
         "      pack.seed: [1, 2, 3]\n" +
         more;
}

// F_Y over packings: the yield_seeds experiment, one search per pack.seed;
// mean of the midpoints, its standard error, the range.
TEST(ReportSeeds, YieldForceOverPackingsWithItsSpread) {
  TempDir dir;
  ArtifactStore store{dir.path};
  const std::string text = seeds_config();
  const std::string path = (dir.path / "seeds.yaml").string();
  std::ofstream(path) << text;
  const io::Config cfg = io::load_config(path, model::paper_schema());
  TaskGraph g = TaskGraph::build(cfg, {});
  const double midpoints[3] = {0.019, 0.020, 0.022};
  int saved = 0;
  for (const auto& t : g.tasks()) {
    if (t->stage->name() != "yield" || t->config.real("scene.Delta") != 15.0) continue;
    if (t->config.integer("scene.N") != 4000 || t->config.real("scene.aspect_ratio") != 1.5)
      continue;  // the extensions' boxes (box_yield_*)
    const std::int64_t seed = t->config.integer("pack.seed");
    if (seed < 1 || seed > 3) continue;
    const double f = midpoints[seed - 1];
    io::ArtifactData y;
    y.put("probe_force", {f - 0.001, f + 0.001}, "k_n d", "");
    y.put_scalar_int("probes_creeping_on_max_time", 0, "1", "");
    y.set_attribute("status", "done");
    y.put_scalar("F_lo", f - 0.001, "k_n d", "");
    y.put_scalar("F_hi", f + 0.001, "k_n d", "");
    y.put_scalar("F_Y", f, "k_n d", "");
    y.put_scalar("F_Y_over_mu_b_m_g", f / 2e-5, "1", "");
    save(store, *t, std::move(y), 1.0);
    ++saved;
  }
  ASSERT_EQ(saved, 3);
  const Report r = make_report(cfg, path, store);
  const ReportRow& s = row(r, "yield.F_Y_seeds");
  const double mean = (0.019 + 0.020 + 0.022) / 3.0;
  const double sd = std::sqrt(
      (std::pow(0.019 - mean, 2) + std::pow(0.020 - mean, 2) + std::pow(0.022 - mean, 2)) / 2.0);
  EXPECT_NEAR(s.ours_value, mean, 1e-15);
  EXPECT_NEAR(s.ours_hi - s.ours_value, 2.0 * sd / std::sqrt(3.0), 1e-15);
  EXPECT_TRUE(contains(s.ours, "range [0.019, 0.022], 3 packings")) << s.ours;
  // 1.8e-2 lies below mean - 2 se = 0.0186.
  EXPECT_TRUE(contains(s.verdict, "differs by +13%")) << s.verdict;
}

// F_Y against Delta is held against the spread over packings: a change with
// Delta within twice that spread agrees with "almost unchanged", a larger one
// differs.
TEST(ReportSeeds, DeltaIndependenceIsHeldAgainstThePackingsSpread) {
  TempDir dir;
  const std::string text = seeds_config(
      "  yield_delta:\n"
      "    target: yield\n"
      "    fixed:\n"
      "      drag:\n"
      "        min_time: 1000.0\n"
      "        max_time: 4000.0\n"
      "      yield:\n"
      "        relative_width: 0.5\n"
      "        max_probes: 4\n"
      "    grid:\n"
      "      scene.Delta: [15.0, 20.0, 30.0]\n");
  const std::string path = (dir.path / "delta.yaml").string();
  std::ofstream(path) << text;
  const io::Config cfg = io::load_config(path, model::paper_schema());
  // Packings at 15d: 0.019, 0.020, 0.022 (sd 0.00153); the base packing at
  // 20d and 30d as given.
  auto verdict = [&](double at_20, double at_30, std::string* ours) {
    TempDir cache;
    ArtifactStore store{cache.path};
    TaskGraph g = TaskGraph::build(cfg, {});
    const double seeds[3] = {0.019, 0.020, 0.022};
    int saved = 0;
    for (const auto& t : g.tasks()) {
      if (t->stage->name() != "yield" || t->config.real("bottom.mu_b") != 0.2) continue;
      if (t->config.integer("scene.N") != 4000 || t->config.real("scene.aspect_ratio") != 1.5)
        continue;  // the extensions' boxes (box_yield_*)
      const double delta = t->config.real("scene.Delta");
      const std::int64_t seed = t->config.integer("pack.seed");
      double f = 0;
      if (delta == 15.0 && seed >= 1 && seed <= 3)
        f = seeds[seed - 1];
      else if (delta == 20.0 && seed == 1)
        f = at_20;
      else if (delta == 30.0 && seed == 1)
        f = at_30;
      else
        continue;
      io::ArtifactData y;
      y.put("probe_force", {f - 0.0005, f + 0.0005}, "k_n d", "");
      y.put_scalar_int("probes_creeping_on_max_time", 0, "1", "");
      y.set_attribute("status", "done");
      y.put_scalar("F_lo", f - 0.0005, "k_n d", "");
      y.put_scalar("F_hi", f + 0.0005, "k_n d", "");
      y.put_scalar("F_Y", f, "k_n d", "");
      y.put_scalar("F_Y_over_mu_b_m_g", f / 2e-5, "1", "");
      save(store, *t, std::move(y), 1.0);
      ++saved;
    }
    EXPECT_EQ(saved, 5);
    const Report r = make_report(cfg, path, store);
    const ReportRow& d = row(r, "yield.delta_independent");
    *ours = d.ours;
    return d.verdict;
  };
  std::string ours;
  // sd over Delta of 0.019, 0.0195, 0.020 is 0.0005 <= 2 x 0.00153.
  EXPECT_TRUE(contains(verdict(0.0195, 0.020, &ours), "agrees")) << ours;
  EXPECT_TRUE(contains(ours, "sd over Δ 0.0005")) << ours;
  EXPECT_TRUE(contains(ours, "over 3 packings at Δ = 15d 0.0015")) << ours;
  // 0.019, 0.0195, 0.030: sd 0.0062 > 2 x 0.00153.
  EXPECT_TRUE(contains(verdict(0.0195, 0.030, &ours), "differs")) << ours;
}

}  // namespace
}  // namespace granudrag::pipeline
