scene:
  phi: 0.8
  phi: 0.82
extends: a.yaml
extends: b.yaml
