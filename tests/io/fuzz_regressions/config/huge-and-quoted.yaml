scene:
  phi: "0.80"
  N: 1e308
drag:
  max_time: 1e308
  sample_interval: 1e-300
