# Small enough to run inside `make test`; physics as in paper.yaml, far fewer
# and shorter runs.
extends: paper.yaml
equilibrate:
  max_time: 500.0
drag:
  # Far shorter than V's relaxation (~5000 t0): ci speeds are transient speeds,
  # they only show that the pair moves. Moving runs stop after min_time.
  max_time: 2000.0
  min_time: 1000.0
  target_rel_error: 0.1
figchain:
  forces: [0.012, 0.05]   # the stress_fields run (stuck) and the fig2_delta point (moving)
frames:
  count: 6               # a short movie: the encoder and the frames, not the film
  interval: 20.0
movie:
  force: 0.05
  width: 3.4
  dpi: 72.0
experiments:
  fig2_delta:
    target: steady
    grid:
      scene.Delta: [20.0]
      drag.force: [0.02, 0.05]
  fig2_phi:
    target: steady
    grid:
      scene.phi: [0.82]
      drag.force: [0.05]
  fig2_single:
    target: steady
    fixed:
      scene:
        N_intruder: 1
    grid:
      drag.force: [0.05]
  fig4_yield:
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:              # the verdicts must be right: arrest at 0.018 comes at ~3000 t0
        min_time: 1000.0
        max_time: 4000.0
      yield:
        relative_width: 0.5
        max_probes: 4
    grid:
      bottom.mu_b: [0.2]
  yield_seeds:            # one packing here: the same task as fig4_yield's mu_b = 0.2 search
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:
        min_time: 1000.0
        max_time: 4000.0
      yield:
        relative_width: 0.5
        max_probes: 4
    grid:
      pack.seed: [1]
  yield_delta:            # Delta = 15d: the same task as fig4_yield's search
    target: yield
    fixed:
      drag:
        min_time: 1000.0
        max_time: 4000.0
      yield:
        relative_width: 0.5
        max_probes: 4
    grid:
      scene.Delta: [15.0, 20.0]
  figA1_three:
    target: steady
    fixed:
      scene:
        N_intruder: 3
    grid:
      drag.force: [0.05]
  stress_fields:
    target: fit
    fixed:
      drag:
        force: 1.2e-2      # safely below yield, so that the short ci drag runs end stuck
      stress:
        seeds: 2
        frames: 4
        frame_interval: 5.0
  # The extensions study (configs/extensions.yaml) in miniature, for its
  # figures' regression: the Lx = 31d boxes of both families beside the base
  # box (its search is fig4_yield's), one short speed run, two gaps.
  box_yield_nu:
    target: yield
    fixed:
      scene:
        Delta: 15.0
      drag:
        min_time: 1000.0
        max_time: 4000.0
      yield:
        relative_width: 0.5
        max_probes: 4
    grid:
      scene.N: [1000, 4000]
  box_yield_ly31:
    target: yield
    fixed:
      scene: {Delta: 15.0, N: 2000, aspect_ratio: 3.0}
      drag: {min_time: 1000.0, max_time: 4000.0}
      yield: {relative_width: 0.5, max_probes: 4}
  box_steady_nu:
    target: steady
    fixed:
      scene: {Delta: 15.0}
    grid:
      scene.N: [1000]
      drag.force: [0.05]
  gap_rigid:               # Delta = 20d: the fig2_delta point
    target: steady
    grid:
      scene.Delta: [11.0, 20.0]
      drag.force: [0.05]
  gap_independent:
    target: steady
    fixed:
      intruder: {motion: independent}
    grid:
      scene.Delta: [11.0]
      drag.force: [0.05]
