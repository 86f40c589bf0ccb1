source: Push
fields:
  k_3: 0.0
  v_max: 0
