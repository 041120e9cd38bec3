# Long drag runs behind docs/steady-state.md: a sample of the Fig. 2 / A.1
# points that end on drag.max_time in the full profile, run to 1e5 t0 with no
# early stop (min_time = max_time), so that V(t) shows whether and when it
# settles. Physics as in paper.yaml. The first 16000 t0 of every run are the
# full profile's run of the same point, step for step.
#   build/granudrag run configs/steady-study.yaml --jobs 2 --target long_pair \
#     --target long_pair_seed2 --target long_delta --target long_phi \
#     --target long_three --target long_single   (the paper's experiments, which
#     this file inherits, are not targets here)
#   build/bench/study_steady configs/steady-study.yaml --out out/steady-study
extends: paper.yaml
drag:
  min_time: 100000.0
  max_time: 100000.0
experiments:
  long_pair:
    description: "two intruders, Delta = 20 d, phi = 0.80: two forces, two packings at F = 0.05"
    target: drag
    grid:
      drag.force: [0.03, 0.05]
  long_pair_seed2:
    description: "the same at F = 0.05, a second packing"
    target: drag
    fixed:
      drag:
        force: 0.05
      pack:
        seed: 2
    grid:
      scene.Delta: [20.0]
  long_delta:
    description: "two intruders at phi = 0.80, Delta = 12 d and 30 d"
    target: drag
    fixed:
      drag:
        force: 0.045
    grid:
      scene.Delta: [12.0, 30.0]
  long_phi:
    description: "two intruders at Delta = 20 d, phi = 0.78 and 0.82"
    target: drag
    fixed:
      drag:
        force: 0.045
    grid:
      scene.phi: [0.78, 0.82]
  long_three:
    description: "three intruders, Delta = 20 d, phi = 0.80, F = 0.05, two packings"
    target: drag
    fixed:
      scene:
        N_intruder: 3
      drag:
        force: 0.05
    grid:
      pack.seed: [1, 2]
  long_single:
    description: "one intruder, phi = 0.80, F = 0.05"
    target: drag
    fixed:
      scene:
        N_intruder: 1
      drag:
        force: 0.05
    grid:
      pack.seed: [1]
