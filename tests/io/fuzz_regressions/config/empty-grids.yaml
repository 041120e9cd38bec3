experiments:
  x:
    target: steady
    grid: {}
  y:
    grid:
      scene.Delta: []
