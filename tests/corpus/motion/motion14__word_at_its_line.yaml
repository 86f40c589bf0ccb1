source: Push
fields:
  k_3: 0.0
  c_F3: push
