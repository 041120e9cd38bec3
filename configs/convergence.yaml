# Time-step convergence of the steady drag speed (docs/accuracy.md, study 1c):
# the paper scene with the ci profile's short equilibration, one drag run of
# exactly 1000 t0 at F = 0.05 k_n d per time step t_c/25, t_c/50 (the default)
# and t_c/100. Each time step gets its own pack -> equilibrate -> drag ->
# steady chain (the time step is a dynamics key), so the runs differ by the
# time step and by the chaos it seeds, nothing else. Run with
#   granudrag run configs/convergence.yaml --target dt_convergence --cache DIR
extends: ci.yaml
experiments:
  dt_convergence:
    description: "V at F = 0.05 after 1000 t0 against the time step (t_c/25, t_c/50, t_c/100)"
    target: steady
    fixed:
      drag:
        force: 0.05        # k_n d, well above yield: the pair flows
        min_time: 1000.0   # t0: every run is exactly 1000 t0 long
        max_time: 1000.0
    grid:
      integration.tc_fraction: [0.04, 0.02, 0.01]
  # Study 1c, long form: the same force and chain, every drag run exactly
  # 16000 t0, V read over 8000-16000 t0 (after the transient of ~8000 t0 at
  # F = 0.05), at t_c/50 ... t_c/400. Run with
  #   granudrag run configs/convergence.yaml --target dt_convergence_long --cache DIR --jobs 2
  dt_convergence_long:
    description: "V at F = 0.05 over 8000-16000 t0 against the time step (t_c/50 ... t_c/400)"
    target: steady
    fixed:
      drag:
        force: 0.05
        min_time: 16000.0
        max_time: 16000.0
    grid:
      integration.tc_fraction: [0.02, 0.01, 0.005, 0.0025]
