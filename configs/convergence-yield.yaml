# F_Y against the time step (docs/accuracy.md, study 1d): the paper profile's
# yield search at mu_b = 0.2, Delta = 15 d (Fig. 4's point, seed 1), repeated
# at dt = t_c/10 ... t_c/400 with a bracket of 2% instead of 5%. Each time
# step gets its own pack -> equilibrate -> yield chain (the time step is a
# dynamics key). Run with
#   granudrag run configs/convergence-yield.yaml --target yield_dt --cache DIR --jobs 2
#   bench_accuracy --only yield_dt --yield-cache DIR
# (docs/accuracy.md, study 1d: the table, the figure and the run time). With
# rotating disks the two coarsest requests are capped at t_c/37.7.
extends: paper.yaml
experiments:
  yield_dt:
    description: "F_Y at mu_b = 0.2, Delta = 15d against the time step t_c/10 ... t_c/400"
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:                # as the paper's fig4_yield
        min_time: 4000.0
        max_time: 8000.0
      yield:
        relative_width: 0.02
    grid:
      integration.tc_fraction: [0.1, 0.04, 0.02, 0.01, 0.005, 0.0025]
