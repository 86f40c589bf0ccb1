source: Lift
fields:
  x_off: [0.0, .inf, 0.2]
