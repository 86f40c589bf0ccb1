params:
  contributions: {type: list, description: motion contributions of this tick}
  align_step_m: {type: float, default: 0.02}
skills: [Align, Push]
tree:
  processor: ParallelFf
  name: Insert
  children:
    - skill: Branch1
    - skill: MotionCtrl
      remap: {step_m: align_step_m}
