# Lower statistics for a look in about ten minutes; physics as in paper.yaml.
extends: paper.yaml
equilibrate:
  max_time: 2000.0
drag:
  # V is within ~2-5% of its plateau after 5000 t0 at F = 0.03-0.04 (paper profile:
  # 8000); runs that end on max_time are flagged in the steady artifacts.
  min_time: 5000.0
  max_time: 8000.0
  target_rel_error: 0.05
figchain:
  forces: [0.016, 0.035]  # the stress_fields run (stuck) and a fig2_delta point (moving)
frames:
  count: 60
movie:
  force: 0.035
experiments:
  fig2_delta:
    target: steady
    grid:
      scene.Delta: [15.0, 20.0]
      drag.force: [0.025, 0.035, 0.045]
  fig2_phi:
    target: steady
    grid:
      scene.phi: [0.82]
      drag.force: [0.025, 0.035, 0.045]
  fig2_single:
    target: steady
    fixed:
      scene:
        N_intruder: 1
    grid:
      drag.force: [0.025, 0.035, 0.045]
  fig4_yield:
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:              # as paper.yaml: arrest can come ~3000 t0 after the start
        min_time: 4000.0
        max_time: 6000.0
      yield:
        relative_width: 0.2
    grid:
      bottom.mu_b: [0.1, 0.2]
  yield_seeds:            # one packing here: the same task as fig4_yield's mu_b = 0.2 search
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:
        min_time: 4000.0
        max_time: 6000.0
      yield:
        relative_width: 0.2
    grid:
      pack.seed: [1]
  yield_delta:             # Delta = 15d: the same task as fig4_yield's mu_b = 0.2 search
    target: yield
    fixed:
      drag:
        min_time: 4000.0
        max_time: 6000.0
      yield:
        relative_width: 0.2
    grid:
      scene.Delta: [15.0, 20.0]
  figA1_three:
    target: steady
    fixed:
      scene:
        N_intruder: 3
    grid:
      drag.force: [0.025, 0.045]
  stress_fields:
    target: fit
    fixed:
      drag:
        force: 1.6e-2
      stress:
        seeds: 4
        frames: 10
        frame_interval: 20.0
