// granudrag against LAMMPS on the paper scene (docs/performance.md).
//
// The same state runs in both codes for the same number of steps with the
// same dt, contact law and boundary conditions, and the throughput
// (particle-steps per second of the time-stepping loop, set-up excluded) is
// compared, runs interleaved A B A B so that machine load affects both:
//   - scene: N = 4000 (3876 mobile, 124 wall disks) plus two intruders,
//     D = 10 d, Delta = 20 d, phi = 0.80, packed and warmed up by granudrag
//     (20000 steps at F_drag = 2.5e-2 k_n d), then written to a LAMMPS data
//     file with positions, velocities and spins;
//   - contact law: LAMMPS `pair_style granular` with `hooke k_n eta_n`,
//     `damping velocity` (F = -eta v_n with eta itself, not eta times the
//     effective mass as gran/hooke/history does), `tangential
//     linear_history k_t 1.0 mu` (eta_t = 1.0 eta_n): the paper's Eqs. (2-3)
//     with k_n = k_t = 1, eta_n = eta_t = 1, mu = 0.2. Tangential springs
//     start from zero in LAMMPS (the warm-up's are not exported);
//   - disks rotate (`fix nve/sphere disc`: inertia m r^2/2, as ours); wall
//     disks are particles with no integrator (fixed), their mutual pairs
//     excluded from the neighbour list; intruders are big particles moved
//     by `fix nve` in x only (`setforce NULL 0 NULL`, no spin), each on its
//     own (our `intruder.motion: independent`; the rigid pair of the paper
//     costs the same), pulled by `fix addforce`; neighbour style `multi`;
//   - bottom friction: off in both, or on in both as -mu_b m g v/|v|
//     (LAMMPS: `fix addforce` with atom-style variables; ours: the naive
//     sign law, BottomFriction::NaiveSign).
// LAMMPS runs serially (`lmp`) and with 2 MPI ranks (`mpirun -np 2 lmp`);
// granudrag with 1 and 2 OpenMP threads. The one-core runs of both codes
// are pinned to the same CPU (this VM's CPUs differ in speed). The check
// that the two codes simulate the same thing: the intruder displacement
// over the run.
//
//   bench_lammps [steps] [pairs] [workdir] [lammps_skin]
//     defaults 5000 steps, 3 interleaved pairs per setting, /tmp/granudrag-lammps,
//     LAMMPS's neighbour skin equal to ours
//   bench_lammps --ours-only [steps] [repeats] [off|on|both] [skin] [threads]
//     granudrag alone on the same start state (bottom friction off and/or
//     on; default skin, 1 thread), for profiling and for choosing the
//     neighbour skin: no LAMMPS needed
//   bench_lammps --speedup [steps] [pairs] [off|on|both]
//     granudrag's 2-thread speed-up alone, from runs on 1 and 2 threads
//     interleaved in one process (also printed after the main table)
//   bench_lammps --scaling [max_N] [steps] [workdir]
//     the cost per particle-step of both codes against N: the paper's set-up
//     at N = 1k, 4k, 16k, 64k, 256k (box from the size model, as
//     bench_scaling), 500 warm-up steps, then max(`steps` (default 1000),
//     4e7 / N) steps in each code, bottom friction off, on one core and on two
//     (2 threads, 2 MPI ranks), runs interleaved (ours, LAMMPS, ours on two,
//     LAMMPS on two, and again; best of two each): shows whether a rise with
//     N is the machine's memory or one code's, and each code's speed-up on
//     two cores at every N
#include <sched.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core_latency.h"
#include "dem/dem.h"
#include "size_scene.h"

using namespace granudrag::dem;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Timing {
  double seconds = 0.0;                 // time-stepping loop only
  double displacement = 0.0;            // mean intruder x displacement over the run, d
  long long rebuilds = 0;               // neighbour-list rebuilds (ours)
  long long draws = 0;                  // contact-list draws (ours)
  long long pairs = 0, near_pairs = 0;  // contact-list and near-list pairs at the end (ours)
  long long far_contacts = 0;           // pair-steps of touching far pairs (ours)
};

// Pins the calling thread (and so the LAMMPS processes it starts, which
// inherit it) to one CPU, or gives it back every CPU it had: the two codes
// of a one-core pair then run on the same CPU, since this VM's CPUs differ
// in speed (docs/performance.md). Returns the CPU pinned to, -1 if none.
int pin_to_one_cpu(bool pin) {
  static cpu_set_t all;
  static bool saved = false;
  if (!saved) {
    CPU_ZERO(&all);
    if (::sched_getaffinity(0, sizeof all, &all) != 0) return -1;
    saved = true;
  }
  if (!pin) {
    ::sched_setaffinity(0, sizeof all, &all);
    return -1;
  }
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &all)) {
      cpu_set_t one;
      CPU_ZERO(&one);
      CPU_SET(c, &one);
      return ::sched_setaffinity(0, sizeof one, &one) == 0 ? c : -1;
    }
  return -1;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// LAMMPS data file: atom_style sphere (id type diameter density x y z), types
// 1 small, 2 large, 3 wall, 4 intruder; velocities with spins.
void write_data(const std::string& path, const Scene& scene, const State& s) {
  std::ofstream out(path);
  out.precision(17);
  const double lx = scene.lx, ly = scene.ly;
  out << "granudrag paper scene\n\n" << s.size() << " atoms\n4 atom types\n\n";
  out << -0.5 * lx << " " << 0.5 * lx << " xlo xhi\n";
  out << -0.5 * ly - 1.0 << " " << 0.5 * ly + 1.0 << " ylo yhi\n";
  out << "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  const double density = 4.0 / kPi;  // mass per area: m = 1 for d = 1
  for (std::size_t i = 0; i < s.size(); ++i) {
    int type = 1;
    if (s.kind[i] == std::int32_t(Kind::Wall))
      type = 3;
    else if (s.kind[i] == std::int32_t(Kind::Intruder))
      type = 4;
    else if (s.species[i] == std::int32_t(Species::Large))
      type = 2;
    out << i + 1 << " " << type << " " << 2.0 * s.radius[i] << " " << density << " " << s.x[i]
        << " " << s.y[i] << " 0\n";
  }
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < s.size(); ++i)
    out << i + 1 << " " << s.vx[i] << " " << s.vy[i] << " 0 0 0 "
        << (s.omega.empty() ? 0.0 : s.omega[i]) << "\n";
}

// `hooke_history`: LAMMPS's classic pair gran/hooke/history instead of pair
// granular. Its dashpots are gamma m_eff v, one gamma for all pairs: gamma =
// eta / m_eff of the small-small pair (2 / t0) makes the small-small pairs
// exact; small-large, large-large and disk-intruder pairs are then damped
// more than ours (m_eff > m/2). A faster, less general kernel, for fairness.
void write_input(const std::string& path, const std::string& data, double dt, long steps,
                 double drag, bool bottom_friction, double mu_b, double g, std::size_t n,
                 double skin, bool hooke_history = false) {
  std::ofstream in(path);
  in.precision(17);
  in << "units lj\ndimension 2\natom_style sphere\natom_modify map array\nboundary p f p\n"
     << "comm_modify vel yes\n"
     << "read_data " << data << "\n";
  for (int t = 1; t <= 4; ++t) in << "set type " << t << " density/disc " << 4.0 / kPi << "\n";
  in << "group mobile type 1 2\ngroup intruders type 4\n"
     << (hooke_history ? "pair_style gran/hooke/history 1.0 1.0 2.0 2.0 0.2 1\npair_coeff * *\n"
                       : "pair_style granular\npair_coeff * * hooke 1.0 1.0 tangential "
                         "linear_history 1.0 1.0 0.2 damping velocity\n")
     << "neighbor " << skin << " multi\nneigh_modify every 1 delay 0 check yes exclude type 3 3\n"
     << "timestep " << dt << "\n"
     << "fix integrate mobile nve/sphere disc\n"
     << "fix move_intruders intruders nve\n"
     << "fix x_only intruders setforce NULL 0.0 NULL\n"
     << "fix pull intruders addforce " << drag << " 0.0 0.0\n"
     << "fix plane all enforce2d\n";
  if (bottom_friction) {
    in << "variable speed atom sqrt(vx*vx+vy*vy)\n"
       << "variable fbx atom -" << mu_b * g << "*mass*vx/(v_speed+1.0e-300)\n"
       << "variable fby atom -" << mu_b * g << "*mass*vy/(v_speed+1.0e-300)\n"
       << "fix bottom mobile addforce v_fbx v_fby 0.0\n";
  }
  in << "variable xa equal x[" << n - 1 << "]\nvariable xb equal x[" << n << "]\n"
     << "thermo_style custom step v_xa v_xb\nthermo_modify norm no\nthermo " << steps << "\n"
     << "run " << steps << "\n";
}

std::string run_command(const std::string& cmd) {
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t k = std::fread(buf, 1, sizeof buf, p)) out.append(buf, k);
  if (::pclose(p) != 0) {
    std::fprintf(stderr, "command failed: %s\n%s\n", cmd.c_str(), out.c_str());
    std::exit(1);
  }
  return out;
}

// LAMMPS: "Loop time of T on P procs for S steps" and the two thermo rows.
Timing run_lammps(const std::string& dir, int ranks, double lx,
                  const std::string& input = "in.paper") {
  const std::string lmp = ranks == 1 ? "lmp"
                                     : "mpirun --allow-run-as-root --oversubscribe -np " +
                                           std::to_string(ranks) + " lmp";
  const std::string out =
      run_command("cd " + dir + " && OMP_NUM_THREADS=1 " + lmp + " -log none -in " + input);
  Timing t;
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(R"(Loop time of ([0-9.eE+-]+) on)"))) {
    std::fprintf(stderr, "no loop time in LAMMPS output:\n%s\n", out.c_str());
    std::exit(1);
  }
  t.seconds = std::stod(m[1].str());
  // Thermo rows "step xa xb": the first and the last.
  std::vector<std::vector<double>> rows;
  std::istringstream lines(out);
  std::string line;
  bool in_table = false;
  while (std::getline(lines, line)) {
    if (line.find("Step") != std::string::npos && line.find("v_xa") != std::string::npos) {
      in_table = true;
      continue;
    }
    if (in_table) {
      std::istringstream f(line);
      std::vector<double> r(3);
      if (f >> r[0] >> r[1] >> r[2])
        rows.push_back(r);
      else
        in_table = false;
    }
  }
  if (rows.size() >= 2) {
    auto unwrap = [&](double d) { return d - lx * std::round(d / lx); };
    // Each intruder moves much less than lx in one run.
    t.displacement =
        0.5 * (unwrap(rows.back()[1] - rows.front()[1]) + unwrap(rows.back()[2] - rows.front()[2]));
  }
  return t;
}

Timing run_granudrag(const Scene& scene, const DynamicsParams& p, const State& start, long steps) {
  Simulation sim(scene, p, start);
  const double x0 = 0.5 * (sim.intruder_x(0) + sim.intruder_x(1));
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(steps);
  Timing t;
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.displacement = 0.5 * (sim.intruder_x(0) + sim.intruder_x(1)) - x0;
  t.rebuilds = sim.neighbor_rebuilds();
  t.draws = sim.contact_list_draws();
  t.pairs = sim.neighbor_pairs();
  t.near_pairs = sim.near_pairs();
  t.far_contacts = sim.far_pair_contacts();
  return t;
}

int ours_only(const Scene& scene, const DynamicsParams& p, const State& start, long steps,
              int repeats, const std::string& which) {
  for (bool friction : {false, true}) {
    if (which == (friction ? "off" : "on")) continue;
    DynamicsParams q = p;
    q.bottom_friction = friction ? BottomFriction::NaiveSign : BottomFriction::Off;
    double best = 0.0;
    Timing t;
    for (int k = 0; k < repeats; ++k) {
      t = run_granudrag(scene, q, start, steps);
      best = std::max(best, double(start.size()) * double(steps) / t.seconds);
    }
    std::printf(
        "%-18s best of %d: %.4g particle-steps/s, dx %.4f d, %lld list rebuilds, %lld contact "
        "list draws, %lld contact pairs (%lld near), %lld far pair contacts\n",
        friction ? "on (sign law)" : "off", repeats, best, t.displacement, t.rebuilds, t.draws,
        t.pairs, t.near_pairs, t.far_contacts);
  }
  return 0;
}

State warmed_start(const Scene& scene, const DynamicsParams& p) {
  PackParams pp;
  pp.target_phi = 0.80;
  const PackResult packed = pack(scene, pp, 2024);
  Simulation warm(scene, p, packed.state);
  warm.run(20000);
  return warm.state();
}

// The benchmark's dynamics: rotating disks, F_drag = 2.5e-2 k_n d, each
// intruder on its own (as the LAMMPS side moves them).
DynamicsParams benchmark_dynamics() {
  DynamicsParams p;
  p.drag_force = 2.5e-2;
  p.rotation = true;
  p.intruder_motion = IntruderMotion::Independent;
  return p;
}

}  // namespace

// Whether LAMMPS's `lmp` is on the PATH; says how to get it when not.
bool lmp_found() {
  if (std::system("command -v lmp > /dev/null") == 0) return true;
  std::fprintf(stderr, "lmp not found: install Debian's lammps (scripts/bench.sh does)\n");
  return false;
}

// The cost per particle-step of both codes against N, and their speed-ups
// on two cores (--scaling).
int scaling(std::int64_t max_n, long steps, const std::string& dir) {
  ::mkdir(dir.c_str(), 0755);
  const int cpu = pin_to_one_cpu(true);
  if (cpu >= 0) std::printf("one-core runs of both codes on CPU %d\n", cpu);
  std::printf("%8s %8s %14s %14s %8s %14s %14s %12s %12s\n", "N", "steps", "ours p-s/s",
              "LAMMPS p-s/s", "ratio", "ours ns/p-step", "LAMMPS ns/p-s", "ours 2 thr",
              "LAMMPS 2 rk");
  for (std::int64_t n : {1000, 4000, 16000, 64000, 256000}) {
    if (n > max_n) break;
    const Scene scene = granudrag::bench::size_model_scene(n);
    const PackParams pp = granudrag::bench::size_model_packing();
    DynamicsParams p = benchmark_dynamics();
    p.bottom_friction = BottomFriction::Off;
    State start;
    {
      Simulation warm(scene, p, pack(scene, pp, 2024).state);
      warm.run(500);
      start = warm.state();
    }
    const long run_steps = std::max<long>(steps, static_cast<long>(4e7 / double(n)));
    const double dt = default_time_step(scene, p.contact);
    write_data(dir + "/scaling.data", scene, start);
    write_input(dir + "/in.scaling", "scaling.data", dt, run_steps, p.drag_force, false,
                p.mu_bottom, p.gravity, start.size(), p.neighbor_skin);
    double ours = 0.0, theirs = 0.0, ours2 = 0.0, theirs2 = 0.0;
    const double work = double(start.size()) * double(run_steps);
    DynamicsParams p2 = p;
    p2.threads = 2;
    for (int k = 0; k < 2; ++k) {
      pin_to_one_cpu(true);
      ours = std::max(ours, work / run_granudrag(scene, p, start, run_steps).seconds);
      theirs = std::max(theirs, work / run_lammps(dir, 1, scene.lx, "in.scaling").seconds);
      pin_to_one_cpu(false);
      ours2 = std::max(ours2, work / run_granudrag(scene, p2, start, run_steps).seconds);
      theirs2 = std::max(theirs2, work / run_lammps(dir, 2, scene.lx, "in.scaling").seconds);
    }
    std::printf("%8zu %8ld %14.4g %14.4g %8.2f %14.1f %14.1f %11.2fx %11.2fx\n", start.size(),
                run_steps, ours, theirs, ours / theirs, 1e9 / ours, 1e9 / theirs, ours2 / ours,
                theirs2 / theirs);
    std::fflush(stdout);
  }
  pin_to_one_cpu(false);
  return 0;
}

// The 2-thread speed-up from runs on 1 and 2 threads interleaved (1, 2,
// 1, 2, ...) in this process, bottom friction off and/or on (`which`);
// prints each and returns the median of the last. The rows of the main
// table are a minute apart, and this VM's cores change speed from second
// to second (docs/performance.md).
double interleaved_speedups(const Scene& scene, const DynamicsParams& p, const State& start,
                            long steps, int pairs, const std::string& which) {
  const std::size_t n = start.size();
  double last = 0.0;
  for (bool friction : {false, true}) {
    if (which == (friction ? "off" : "on")) continue;
    DynamicsParams q = p;
    q.bottom_friction = friction ? BottomFriction::NaiveSign : BottomFriction::Off;
    std::vector<double> speedups, rate1, rate2;
    for (int k = 0; k < pairs; ++k) {
      q.threads = 1;
      const double one = run_granudrag(scene, q, start, steps).seconds;
      q.threads = 2;
      const double two = run_granudrag(scene, q, start, steps).seconds;
      speedups.push_back(one / two);
      rate1.push_back(double(n) * double(steps) / one);
      rate2.push_back(double(n) * double(steps) / two);
    }
    std::printf("2-thread speed-up, bottom friction %s, interleaved pairs: %.2fx (",
                friction ? "on" : "off", median(speedups));
    for (std::size_t k = 0; k < speedups.size(); ++k)
      std::printf("%s%.2f", k ? " " : "", speedups[k]);
    std::printf("; medians %.4g and %.4g p-s/s)\n", median(rate1), median(rate2));
    std::fflush(stdout);
    last = median(speedups);
  }
  return last;
}

constexpr const char* kUsage =
    "usage: bench_lammps [steps] [pairs] [workdir] [lammps_skin]\n"
    "       bench_lammps --ours-only [steps] [repeats] [off|on|both] [skin] [threads]\n"
    "       bench_lammps --speedup [steps] [pairs] [off|on|both]\n"
    "       bench_lammps --scaling [max_N] [steps] [workdir]\n"
    "(the comment at the top of bench/bench_lammps.cpp says what each prints)\n";

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (argc > 1 && argv[1][0] == '-' && std::string(argv[1]) != "--scaling" &&
      std::string(argv[1]) != "--speedup" && std::string(argv[1]) != "--ours-only") {
    std::fprintf(stderr, "bench_lammps: unknown option '%s'\n%s", argv[1], kUsage);
    return 2;
  }
  if (argc > 1 && std::string(argv[1]) == "--scaling") {
    if (!lmp_found()) return 1;
    return scaling(argc > 2 ? std::atoll(argv[2]) : 256000, argc > 3 ? std::atol(argv[3]) : 1000,
                   argc > 4 ? argv[4] : "/tmp/granudrag-lammps");
  }
  if (argc > 1 && std::string(argv[1]) == "--speedup") {
    const Scene scene = paper_scene();
    const DynamicsParams p = benchmark_dynamics();
    const State start = warmed_start(scene, p);
    interleaved_speedups(scene, p, start, argc > 2 ? std::atol(argv[2]) : 5000,
                         argc > 3 ? std::atoi(argv[3]) : 3, argc > 4 ? argv[4] : "both");
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "--ours-only") {
    const Scene scene = paper_scene();
    const DynamicsParams p = benchmark_dynamics();
    const State start = warmed_start(scene, p);
    DynamicsParams timed = p;
    timed.threads = argc > 6 ? std::atoi(argv[6]) : 1;
    if (argc > 5) timed.neighbor_skin = std::atof(argv[5]);
    return ours_only(scene, timed, start, argc > 2 ? std::atol(argv[2]) : 5000,
                     argc > 3 ? std::atoi(argv[3]) : 3, argc > 4 ? argv[4] : "both");
  }
  const long steps = argc > 1 ? std::atol(argv[1]) : 5000;
  const int pairs = argc > 2 ? std::atoi(argv[2]) : 3;
  if (steps <= 0 || pairs <= 0) {
    std::fprintf(stderr, "bench_lammps: steps (%s) and pairs must be positive integers\n%s",
                 argv[1], kUsage);
    return 2;
  }
  const std::string dir = argc > 3 ? argv[3] : "/tmp/granudrag-lammps";
  // LAMMPS's neighbour skin: ours unless given (to check that its rate does
  // not hinge on it).
  const double lammps_skin = argc > 4 ? std::atof(argv[4]) : DynamicsParams{}.neighbor_skin;
  ::mkdir(dir.c_str(), 0755);
  if (!lmp_found()) return 1;

  const Scene scene = paper_scene();
  const DynamicsParams p = benchmark_dynamics();
  const State start = warmed_start(scene, p);
  const double dt = default_time_step(scene, p.contact);
  const std::size_t n = start.size();
  std::printf("paper scene: %zu particles, dt = %.6f t0, %ld steps per run, %d interleaved pairs\n",
              n, dt, steps, pairs);
  std::printf("neighbour skin: %.3g d (granudrag), %.3g d (LAMMPS)\n", p.neighbor_skin,
              lammps_skin);
  std::printf("%-18s %-8s %14s %14s %8s %12s %12s\n", "bottom friction", "workers",
              "granudrag p-s/s", "LAMMPS p-s/s", "ratio", "dx ours [d]", "dx LAMMPS [d]");

  write_data(dir + "/paper.data", scene, start);
  double serial_ratio = 0.0, ours_rate[2] = {0, 0};
  for (bool friction : {false, true}) {
    write_input(dir + "/in.paper", "paper.data", dt, steps, p.drag_force, friction, p.mu_bottom,
                p.gravity, n, lammps_skin);
    DynamicsParams q = p;
    q.bottom_friction = friction ? BottomFriction::NaiveSign : BottomFriction::Off;
    for (int workers : {1, 2}) {
      q.threads = workers;
      const int cpu = pin_to_one_cpu(workers == 1);
      if (workers == 1 && cpu >= 0) std::printf("    (both codes on CPU %d)\n", cpu);
      if (workers == 2) {
        DynamicsParams one = q;
        one.threads = 1;
        const double capacity = granudrag::bench::two_core_capacity([&] {
          return double(n) * double(steps) / run_granudrag(scene, one, start, steps).seconds;
        });
        std::printf(
            "    core-to-core round trip now: %.0f ns; two-core capacity now: %.2fx (the ceiling "
            "of a 2-worker speed-up)\n",
            granudrag::bench::core_round_trip_ns(), capacity);
      }
      std::vector<double> ours, theirs, ratios;
      Timing last_ours, last_theirs;
      for (int k = 0; k < pairs; ++k) {
        last_ours = run_granudrag(scene, q, start, steps);
        last_theirs = run_lammps(dir, workers, scene.lx);
        const double a = double(n) * double(steps) / last_ours.seconds;
        const double b = double(n) * double(steps) / last_theirs.seconds;
        ours.push_back(a);
        theirs.push_back(b);
        ratios.push_back(a / b);
      }
      std::printf("%-18s %-8s %14.4g %14.4g %8.2f %12.4f %12.4f\n",
                  friction ? "on (sign law)" : "off", workers == 1 ? "1" : "2", median(ours),
                  median(theirs), median(ratios), last_ours.displacement, last_theirs.displacement);
      std::printf("    ratio of each pair:");
      for (double r : ratios) std::printf(" %.2f", r);
      std::printf("\n");
      if (friction) {
        ours_rate[workers - 1] = median(ours);
        if (workers == 1) serial_ratio = median(ratios);
      }
    }
  }
  // The classic kernel, serial, bottom friction off and on.
  for (bool friction : {false, true}) {
    write_input(dir + "/in.paper", "paper.data", dt, steps, p.drag_force, friction, p.mu_bottom,
                p.gravity, n, lammps_skin, true);
    DynamicsParams q = p;
    q.bottom_friction = friction ? BottomFriction::NaiveSign : BottomFriction::Off;
    q.threads = 1;
    pin_to_one_cpu(true);
    std::vector<double> ours, theirs, ratios;
    Timing last_ours, last_theirs;
    for (int k = 0; k < pairs; ++k) {
      last_ours = run_granudrag(scene, q, start, steps);
      last_theirs = run_lammps(dir, 1, scene.lx);
      ours.push_back(double(n) * double(steps) / last_ours.seconds);
      theirs.push_back(double(n) * double(steps) / last_theirs.seconds);
      ratios.push_back(ours.back() / theirs.back());
    }
    std::printf("%-18s %-8s %14.4g %14.4g %8.2f %12.4f %12.4f   (LAMMPS gran/hooke/history)\n",
                friction ? "on (sign law)" : "off", "1", median(ours), median(theirs),
                median(ratios), last_ours.displacement, last_theirs.displacement);
  }
  pin_to_one_cpu(false);
  interleaved_speedups(scene, p, start, steps, pairs, "off");
  const double speedup_on = interleaved_speedups(scene, p, start, steps, pairs, "on");
  std::printf(
      "with bottom friction: granudrag %.2fx LAMMPS serial; granudrag 2-thread speedup %.2fx "
      "(rows), %.2fx (interleaved)\n",
      serial_ratio, ours_rate[1] / ours_rate[0], speedup_on);
  return 0;
}
