# Beyond the paper (docs/extensions.md): the physics of paper.yaml, two
# questions the paper leaves open. `make extensions` (or `granudrag run
# configs/extensions.yaml`) computes the study's two figures, figbox and
# figgap (`targets:` below), and so exactly the experiments below; the
# paper's own experiments, inherited from paper.yaml, are not run. Points shared with paper.yaml (the Lx = 62 d yield searches,
# the rigid gaps of fig2_delta) are the same tasks and come from its cache.
extends: paper.yaml
targets: [figbox, figgap]

# ---------------------------------------------------------------- 1. the box
# F_Y and V(F) against the box width Lx (the drag direction, periodic), at
# the fig4_yield point (Delta = 15 d, mu_b = 0.2) and with disk rotation.
# Two families of boxes, App. A's rule solving for Lx and Ly from N and nu:
#   nu fixed at 1.5 (App. A): N = 1000, 4000, 16000, 64000 give Lx = 31, 62,
#     124, 248 d (Ly = 1.5 Lx: the walls move away as the box grows);
#   Ly fixed at the paper's ~93 d: (N, nu) = (2000, 3), (4000, 1.5),
#     (8000, 0.75), (16000, 0.375) give the same four Lx.
# The probes run as fig4_yield's (drag.min_time 4000, max_time 16000 t0), so
# the Lx = 62 d searches are the paper's yield_seeds tasks.
experiments:
  box_yield_nu:
    description: "F_Y against Lx at nu = 1.5 (App. A's box grown in both directions), Delta = 15d"
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:
        min_time: 4000.0
        max_time: 16000.0
    grid:
      scene.N: [64000, 16000, 4000, 1000]
      pack.seed: [1, 2, 3]
  box_yield_ly31:
    description: "F_Y at Lx = 31d, Ly fixed at ~93d (N = 2000, nu = 3)"
    target: yield
    fixed:
      scene: {Delta: 15.0, N: 2000, aspect_ratio: 3.0}
      drag: {min_time: 4000.0, max_time: 16000.0}
    grid:
      pack.seed: [1, 2, 3]
  box_yield_ly124:
    description: "F_Y at Lx = 124d, Ly fixed at ~93d (N = 8000, nu = 0.75)"
    target: yield
    fixed:
      scene: {Delta: 15.0, N: 8000, aspect_ratio: 0.75}
      drag: {min_time: 4000.0, max_time: 16000.0}
    grid:
      pack.seed: [1, 2, 3]
  box_yield_ly248:
    description: "F_Y at Lx = 248d, Ly fixed at ~93d (N = 16000, nu = 0.375)"
    target: yield
    fixed:
      scene: {Delta: 15.0, N: 16000, aspect_ratio: 0.375}
      drag: {min_time: 4000.0, max_time: 16000.0}
    grid:
      pack.seed: [1, 2, 3]
  # V(F) in the same boxes, two forces above the paper box's F_Y, two
  # packings. Runs of 1-3e4 t0: V is within ~5% of its plateau by 1-1.5e4 t0
  # in the paper box (docs/steady-state.md); a larger box relaxes more
  # slowly, which the steady artifact's stop reason and quality record.
  box_steady_nu:
    description: "V(F) against Lx at nu = 1.5, Delta = 15d"
    target: steady
    fixed:
      scene: {Delta: 15.0}
      drag: {min_time: 10000.0, max_time: 30000.0}
    grid:
      scene.N: [64000, 16000, 4000, 1000]
      drag.force: [0.03, 0.045]
      pack.seed: [1, 2]
  box_steady_ly31:
    description: "V(F) at Lx = 31d, Ly fixed"
    target: steady
    fixed:
      scene: {Delta: 15.0, N: 2000, aspect_ratio: 3.0}
      drag: {min_time: 10000.0, max_time: 30000.0}
    grid:
      drag.force: [0.03, 0.045]
      pack.seed: [1, 2]
  box_steady_ly124:
    description: "V(F) at Lx = 124d, Ly fixed"
    target: steady
    fixed:
      scene: {Delta: 15.0, N: 8000, aspect_ratio: 0.75}
      drag: {min_time: 10000.0, max_time: 30000.0}
    grid:
      drag.force: [0.03, 0.045]
      pack.seed: [1, 2]
  box_steady_ly248:
    description: "V(F) at Lx = 248d, Ly fixed"
    target: steady
    fixed:
      scene: {Delta: 15.0, N: 16000, aspect_ratio: 0.375}
      drag: {min_time: 10000.0, max_time: 30000.0}
    grid:
      drag.force: [0.03, 0.045]
      pack.seed: [1, 2]

# ---------------------------------------------------------------- 2. the gap
# V and the lift on each intruder over the gap Delta - D = 0.5 ... 20 d
# (D = 10 d), three forces above F_Y (~0.019 at mu_b = 0.2), three packings,
# with the paper's run length; the rigid pair (the paper's) and two
# intruders dragged by the same force but free to move apart.
  gap_rigid:
    description: "lift and V against the gap Delta - D, rigid pair"
    target: steady
    grid:
      scene.Delta: [10.5, 11.0, 12.0, 13.0, 15.0, 20.0, 30.0]
      drag.force: [0.025, 0.035, 0.045]
      pack.seed: [1, 2, 3]
  gap_independent:
    description: "lift and V against the gap Delta - D, each intruder dragged on its own"
    target: steady
    fixed:
      intruder: {motion: independent}
    grid:
      scene.Delta: [10.5, 11.0, 12.0, 13.0, 15.0, 20.0, 30.0]
      drag.force: [0.025, 0.035, 0.045]
      pack.seed: [1, 2, 3]
