# The piston's regime map: where each experiment succeeds over the block's misalignment
# magnitude (0-5 mm) x its direction (8 directions), on the gantry — the picture the paper
# does not have (docs/img/regime_map.png, docs/sweeps.md).
#
#   motiontree sweep src/motiontree/tasks/piston/regime.yaml --out out/sweeps/regime
#
# 3 experiments x 11 magnitudes x 8 directions x 2 seeded start poses = 528 trials; every
# cell of A, B and C runs the same two start poses.
sweep: regime
description: Experiments A, B, C over misalignment magnitude x direction (gantry)
task: piston
seed: 0
trials_per_cell: 2
run: {robot: gantry, time_limit_s: 60.0}
factors:
  variant: [A, B, C]
  params.misalignment_mm: {linspace: [0.0, 5.0, 11]}
  params.direction_deg: [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0]
report:
  table: {rows: variant, columns: params.misalignment_mm}     # pooled over the directions
  map: {x: params.misalignment_mm, y: params.direction_deg, panels: variant, polar: true}
