source: Push
fields:
  k_3: 0.0
  k4: 1.0
