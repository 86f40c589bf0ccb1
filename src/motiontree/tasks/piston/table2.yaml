# Table II of the paper (§IV-C): the success rate of experiments A, B and C per bin of the
# block's misalignment, from physics.
#
#   motiontree table2 --trials 20 --robot gantry        (this spec, with the paper's marks)
#   motiontree sweep src/motiontree/tasks/piston/table2.yaml
#
# Trial i of a bin sees the same situation in A, B and C — the misalignment magnitude
# uniform in the bin, its direction uniform, the same start pose (one generator per bin and
# trial: docs/sweeps.md, "Situations") — so the experiments are compared on identical
# situations and only the tree differs.
sweep: table2
description: Table II — experiments A, B, C × misalignment bins 0-1, 1-2, 2-5 mm
task: piston
seed: 0
trials_per_cell: 20
run: {robot: gantry, time_limit_s: 60.0}
factors:
  variant: [A, B, C]
  params.misalignment_mm: {strata: [0.0, 1.0, 2.0, 5.0]}
  params.direction_deg: {uniform: [0.0, 360.0]}
report:
  table: {rows: variant, columns: params.misalignment_mm}
