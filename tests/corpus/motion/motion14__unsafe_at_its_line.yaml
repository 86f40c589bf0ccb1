source: Push
fields:
  k_3: 0.0
  k_1: 1e6
