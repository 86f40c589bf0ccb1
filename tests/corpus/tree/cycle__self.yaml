params:
  contributions: {type: list, description: motion contributions of this tick}
  align_step_m: {type: float, default: 0.02}
skills:
  A: {processor: Sequence, children: [A]}
tree: A
