# The paper's parameters (Sec. 2 and App. A). Units: d = 1, m = 1, k_n = 1,
# time sqrt(m/k_n). Every key is documented with its unit and range in
# src/model/parameters.cpp (`granudrag status` lists the tasks it implies).
scene:
  N: 4000              # all disks, wall disks included (App. A)
  phi: 0.80            # packing fraction
  aspect_ratio: 1.5    # nu
  size_ratio: 1.4      # large/small diameter, number ratio 1:1
  D: 10.0              # intruder diameter, d
  intruder_density: 1.0  # same areal density as the disks: M = (D/d)^2 m = 100 m
  N_intruder: 2
  Delta: 20.0          # intruder spacing, d
contact:
  k_n: 1.0
  k_t: 1.0             # k_t = k_n
  eta_n: 1.0           # sqrt(m k_n): e_n = exp(-pi) = 0.043 for a small-small pair
  eta_t: 1.0           # eta_t = eta_n
  mu: 0.20
  rotation: true       # disks rotate (inertia m r^2/2). Eq. (1) shows translation only, but
                       # without rotation F_Y comes out twice the paper's (docs/log/2026-12-13-yield-study.md)
bottom:
  mu_b: 0.20
  g: 1.0e-4            # k_n d/m
  law: implicit
intruder:
  motion: rigid        # the distance between the intruders is fixed
integration:
  dt: 0                # 0: tc_fraction x t_c
  tc_fraction: 0.02    # t_c/50
pack:
  seed: 1
  max_overlap: 1.0e-3  # d
equilibrate:
  ke_threshold: 1.0e-12
  max_time: 5000.0
drag:
  force: 2.5e-2        # k_n d
  sample_interval: 1.0
  # Run length (docs/steady-state.md, "Long runs"). Runs to 1e5 t0 show that V
  # settles at every sampled point: two intruders reach 0.95 of their plateau by
  # 1-1.5e4 t0 and 0.98 by 1.5-3.5e4 t0, three intruders only by 2.5e4 and 3e4 t0
  # (at 1.6e4 t0 they are 13% below it). Before min_time the stop rule cannot
  # accept a V that is still rising by these few per cent; max_time leaves the
  # slowest points room to pass the stationarity test. A run that reaches
  # max_time is flagged (steady: stop_reason max_time, quality).
  min_time: 20000.0
  max_time: 50000.0
  target_rel_error: 0.02
steady:
  truncation: mser5
  # Stuck = at rest: less than 0.01 d in 500 t0 (V < 2e-5 d/t0). A pair that
  # arrests stops dead (its displacement over the window is 0 to the last
  # digit); one creeping faster than this keeps running until it arrests, moves
  # on, or reaches max_time (docs/steady-state.md, "Stuck or creeping").
  stuck_displacement: 0.01  # d
  stuck_window: 500.0       # t0
yield:
  initial_guess: 900.0      # F_Y / (mu_b m g)
  relative_width: 0.05
run:
  threads: 1

# Sweeps behind the paper's figures. Each point of a grid is one task of the
# target stage; points share their upstream tasks (packing, equilibration)
# whenever the keys those read agree.
# Fig. 2 forces (per intruder): from just above F_Y (~0.02 with rotating disks)
# to 0.05; above ~0.06 nothing is steady in this box (bottom friction of the
# whole bed, docs/log/2026-12-13-yield-study.md), and 0.05 still relaxes until ~8000 t0.
experiments:
  fig2_delta:
    description: "Fig. 2: V* against F*_drag for several Delta at phi = 0.80"
    target: steady
    grid:
      scene.Delta: [12.0, 15.0, 20.0, 30.0]
      drag.force: [0.02, 0.0225, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05]
  fig2_phi:
    description: "Fig. 2: V* against F*_drag for several phi at Delta = 20d"
    target: steady
    grid:
      scene.phi: [0.78, 0.82]
      drag.force: [0.02, 0.0225, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05]
  fig2_single:
    description: "Fig. 2: the single-intruder reference"
    target: steady
    fixed:
      scene:
        N_intruder: 1
    grid:
      drag.force: [0.02, 0.0225, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05]
  fig4_yield:
    description: "Fig. 4: F_Y against mu_b at Delta = 15d"
    target: yield
    fixed:
      scene:
        Delta: 15.0
      # A probe only has to be stuck or moving, not steady. Near F_Y the pair
      # comes to rest up to ~7000 t0 after the start (F = 0.019: 3800 t0 at
      # Delta = 15d, 6700 t0 at 20d), while F = 0.02 creeps at ~2e-3 d/t0 from
      # 2000 to 8000 t0 and then speeds up to 5e-3. No converged verdict
      # before 4000 t0; a probe neither at rest nor converged at 16000 t0
      # counts as moving and is listed in the yield artifact. Below mu_b = 0.2
      # (yield.time_reference_mu_b) both times are stretched by 0.2/mu_b.
      drag:
        min_time: 4000.0
        max_time: 16000.0
    grid:
      bottom.mu_b: [0.05, 0.1, 0.2, 0.3, 0.4, 0.5]
  yield_seeds:
    description: "F_Y at mu_b = 0.2, Delta = 15d over packings: the spread behind Fig. 4's point"
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:                # as fig4_yield, so seed 1 is its mu_b = 0.2 search
        min_time: 4000.0
        max_time: 16000.0
    grid:
      pack.seed: [1, 2, 3, 4]
  yield_delta:
    description: "F_Y against Delta at mu_b = 0.2 (Sec. 3.1: almost unchanged); Delta = 15d is fig4_yield's search"
    target: yield
    fixed:
      drag:                # as fig4_yield
        min_time: 4000.0
        max_time: 16000.0
    grid:
      scene.Delta: [12.0, 15.0, 20.0, 30.0]
  figA1_three:
    description: "Fig. A.1: two against three intruders at Delta = 20d, phi = 0.80"
    target: steady
    fixed:
      scene:
        N_intruder: 3
      # Three intruders relax for 2.5-3.5e4 t0 (docs/steady-state.md, Long runs):
      # at 5e4 t0 the three fastest points still failed the stationarity test.
      # A run that ended on 5e4 t0 is continued, not restarted.
      drag:
        max_time: 80000.0
    grid:
      drag.force: [0.02, 0.0225, 0.025, 0.03, 0.035, 0.04, 0.045, 0.05]
  stress_fields:
    description: "Sec. 3.2, Figs. 5-9: stress fields and the Airy fit below yield, Delta = 20d, phi = 0.80"
    target: fit
    fixed:
      drag:
        force: 1.6e-2      # k_n d, below yield: the intruders are stuck
      stress:
        seeds: 8           # the stuck bed is static: statistics come from packings
        frames: 20
        frame_interval: 50.0
